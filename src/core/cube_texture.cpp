#include "core/cube_texture.h"

#include <algorithm>
#include <cmath>

namespace shadelab {

FaceCoord cubeDirToFace(glm::vec3 d) {
  const glm::vec3 a = glm::abs(d);
  int face;
  float sc, tc, ma;
  // Ties go x, then y, then z (the order of GL's table).
  if (a.x >= a.y && a.x >= a.z) {
    face = d.x >= 0 ? 0 : 1;
    ma = a.x;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (a.y >= a.z) {
    face = d.y >= 0 ? 2 : 3;
    ma = a.y;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
  } else {
    face = d.z >= 0 ? 4 : 5;
    ma = a.z;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
  }
  ma = std::max(ma, 1e-30f);
  return {face, {0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f)}};
}


CubeTexture CubeTexture::fromFaceList(const Image& list, bool mipmapped) {
  const int n = list.height;
  CubeTexture c;
  for (int f = 0; f < 6; ++f) {
    Image face(n, n);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) face.at(x, y) = list.at(f * n + x, y);
    c.faces.push_back(Texture2D::fromImage(std::move(face), Wrap::ClampToEdge, Wrap::ClampToEdge, mipmapped));
  }
  return c;
}

size_t CubeTexture::bytes() const {
  size_t b = 0;
  for (const Texture2D& f : faces) b += f.bytes();
  return b;
}

// A texel index one step outside face `face`: the texel of the neighbouring face whose centre
// is nearest to this texel's (extended) centre direction.
glm::vec3 CubeTexture::seamlessTexel(int level, int face, int i, int j) const {
  const Image& l = faces[face].levels[level];
  const int n = l.width;
  const bool outI = i < 0 || i >= n, outJ = j < 0 || j >= n;
  if (!outI && !outJ) return l.at(i, j);
  auto across = [&](int ii, int jj) {
    const glm::vec3 d = cubeFaceToDir(face, 2.0f * (ii + 0.5f) / n - 1.0f, 2.0f * (jj + 0.5f) / n - 1.0f);
    const FaceCoord fc = cubeDirToFace(d);
    const Image& m = faces[fc.face].levels[level];
    return m.at(std::clamp(int(fc.st.x * n), 0, n - 1), std::clamp(int(fc.st.y * n), 0, n - 1));
  };
  if (outI && outJ) {  // corner: average of the three texels that meet there
    const int ci = std::clamp(i, 0, n - 1), cj = std::clamp(j, 0, n - 1);
    return (l.at(ci, cj) + across(i, cj) + across(ci, j)) / 3.0f;
  }
  return across(i, j);
}

glm::vec3 CubeTexture::bilinear(int level, glm::vec3 dir) const {
  FaceCoord fc = cubeDirToFace(dir);
  // Last line of defence: a non-finite direction samples a face centre, never out of bounds.
  if (!std::isfinite(fc.st.x) || !std::isfinite(fc.st.y)) fc.st = glm::vec2(0.5f);
  const int n = faces[fc.face].levels[level].width;
  const float fu = fc.st.x * n - 0.5f, fv = fc.st.y * n - 0.5f;
  const float iu = std::floor(fu), iv = std::floor(fv);
  const float a = fu - iu, b = fv - iv;
  const int i0 = int(iu), j0 = int(iv);
  return (1 - a) * (1 - b) * seamlessTexel(level, fc.face, i0, j0) + a * (1 - b) * seamlessTexel(level, fc.face, i0 + 1, j0) +
         (1 - a) * b * seamlessTexel(level, fc.face, i0, j0 + 1) + a * b * seamlessTexel(level, fc.face, i0 + 1, j0 + 1);
}

glm::vec3 CubeTexture::sampleLod(glm::vec3 dir, float lod) const {
  if (!(lod > 0.0f) || maxLevel() == 0) return bilinear(0, dir);
  const float d = std::min(lod, float(maxLevel()));
  const int d1 = int(std::floor(d)), d2 = std::min(d1 + 1, maxLevel());
  const float f = d - float(d1);
  const glm::vec3 a = bilinear(d1, dir);
  return f > 0.0f ? glm::mix(a, bilinear(d2, dir), f) : a;
}

}  // namespace shadelab
