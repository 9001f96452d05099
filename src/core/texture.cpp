#include "core/texture.h"

#include <algorithm>
#include <cmath>

namespace shadelab {

Image boxResize(const Image& src, int w, int h) {
  Image dst(w, h);
  if (src.width == 2 * w && src.height == 2 * h) {
    // A mip step: the general loop below when every weight is 1 (sum, in its order, over 4),
    // so the result is the same to the bit at a fraction of the cost.
    for (int y = 0; y < h; ++y) {
      const glm::vec3* r0 = &src.pixels[size_t(2 * y) * src.width];
      const glm::vec3* r1 = r0 + src.width;
      for (int x = 0; x < w; ++x) {
        const glm::dvec3 sum = glm::dvec3(r0[2 * x]) + glm::dvec3(r0[2 * x + 1]) + glm::dvec3(r1[2 * x]) + glm::dvec3(r1[2 * x + 1]);
        dst.pixels[size_t(y) * w + x] = glm::vec3(sum / 4.0);
      }
    }
    return dst;
  }
  const double sx = double(src.width) / w, sy = double(src.height) / h;
  for (int y = 0; y < h; ++y) {
    const double y0 = y * sy, y1 = (y + 1) * sy;
    for (int x = 0; x < w; ++x) {
      const double x0 = x * sx, x1 = (x + 1) * sx;
      glm::dvec3 sum(0.0);
      double wsum = 0.0;
      for (int j = int(y0); j < std::min(int(std::ceil(y1)), src.height); ++j) {
        const double wy = std::min(y1, j + 1.0) - std::max(y0, double(j));
        for (int i = int(x0); i < std::min(int(std::ceil(x1)), src.width); ++i) {
          const double wx = std::min(x1, i + 1.0) - std::max(x0, double(i));
          sum += glm::dvec3(src.at(i, j)) * (wx * wy);
          wsum += wx * wy;
        }
      }
      dst.at(x, y) = glm::vec3(sum / wsum);
    }
  }
  return dst;
}

Texture2D Texture2D::fromImage(Image base, Wrap s, Wrap t, bool mipmapped) {
  Texture2D tex;
  tex.wrapS = s;
  tex.wrapT = t;
  tex.levels.push_back(std::move(base));
  while (mipmapped && (tex.levels.back().width > 1 || tex.levels.back().height > 1)) {
    const Image& prev = tex.levels.back();
    tex.levels.push_back(boxResize(prev, std::max(1, prev.width / 2), std::max(1, prev.height / 2)));
  }
  return tex;
}

size_t Texture2D::bytes() const {
  size_t n = 0;
  for (const Image& l : levels) n += l.pixels.size() * (format == TexelFormat::Rgb9e5 ? 4 : 4 * sizeof(float));
  return n;
}

static int wrapIndex(int i, int n, Wrap w) {
  if (w == Wrap::ClampToEdge) return std::clamp(i, 0, n - 1);
  i %= n;
  return i < 0 ? i + n : i;
}

glm::vec3 Texture2D::texel(int level, int i, int j) const {
  const Image& l = levels[level];
  return l.at(wrapIndex(i, l.width, wrapS), wrapIndex(j, l.height, wrapT));
}

// GL: u' = u * w - 0.5, i0 = floor(u'), alpha = frac(u'), then wrap each index.
glm::vec3 Texture2D::bilinear(int level, glm::vec2 uv) const { return bilinearAt(levels[level], uv, wrapS, wrapT); }

glm::vec3 Texture2D::sampleLod(glm::vec2 uv, float lod) const {
  if (!(lod > 0.0f) || levels.size() == 1) return bilinear(0, uv);  // magnification (c = 0)
  const float d = std::min(lod, float(maxLevel()));
  const int d1 = int(std::floor(d));
  const int d2 = std::min(d1 + 1, maxLevel());
  const float f = d - float(d1);
  const glm::vec3 a = bilinear(d1, uv);
  return f > 0.0f ? glm::mix(a, bilinear(d2, uv), f) : a;
}

float lodFromUvDerivatives(glm::vec2 dx, glm::vec2 dy, glm::vec2 size, int maxLevel) {
  const float rho = std::max(glm::length(dx * size), glm::length(dy * size));
  return std::clamp(std::log2(std::max(rho, 1e-8f)), 0.0f, float(maxLevel));
}

Image bilinearUpsample(const Texture2D& t, int factor) {
  if (factor <= 1) return t.levels[0];
  const int w = t.width() * factor, h = t.height() * factor;
  Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = t.bilinear(0, glm::vec2((x + 0.5f) / w, (y + 0.5f) / h));
  return out;
}

int referenceUpsampling(int quality) {
  return std::max(1, int(std::lround(std::sqrt(double(std::max(quality, 1))))));
}

}  // namespace shadelab
