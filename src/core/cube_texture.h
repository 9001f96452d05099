// GL's cube texture on the CPU (OpenGL 4.6 §8.13, Table 8.19): the face table (faces +X, -X, +Y,
// -Y, +Z, -Z; the major axis picks the face, (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2),
// t = 0 the face's top row) and six GL-rule textures sampled seamlessly. Maps that store a cube
// (mapping/cubemap.h, mapping/isocube.h) and the GL upload (gl/resources.h) share it.
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/texture.h"

namespace shadelab {

struct FaceCoord {
  int face;      // 0..5 = +X, -X, +Y, -Y, +Z, -Z
  glm::vec2 st;  // [0, 1]^2
};
FaceCoord cubeDirToFace(glm::vec3 d);
// Direction (not normalised) through face coordinates sc, tc in [-1, 1] (beyond, for seams).
// Inline: resample (mapping/maps.cpp) takes several a sample. Float, or double (the glossy
// prefilter's texel directions).
template <class T>
inline glm::vec<3, T, glm::defaultp> cubeFaceToDir(int face, T sc, T tc) {
  const T one(1);
  switch (face) {
    case 0: return {one, -tc, -sc};
    case 1: return {-one, -tc, sc};
    case 2: return {sc, one, tc};
    case 3: return {sc, -one, -tc};
    case 4: return {sc, -tc, one};
    default: return {-sc, -tc, -one};
  }
}

// Six square faces with mip chains, sampled like GL with TEXTURE_CUBE_MAP_SEAMLESS: a bilinear
// footprint that leaves a face takes the neighbouring face's texels; at a corner, where only
// three texels exist, the missing one is their average (GL 4.6 §8.14.1 leaves corners to the
// implementation; this is the common choice).
struct CubeTexture {
  std::vector<Texture2D> faces;  // 6, ClampToEdge, same size and levels
  static CubeTexture fromFaceList(const Image& faceList, bool mipmapped);  // 6n x n
  int size() const { return faces.empty() ? 0 : faces[0].width(); }
  int maxLevel() const { return faces.empty() ? 0 : faces[0].maxLevel(); }
  size_t bytes() const;
  glm::vec3 sampleLod(glm::vec3 dir, float lod) const;
  glm::vec3 bilinear(int level, glm::vec3 dir) const;
 private:
  glm::vec3 seamlessTexel(int level, int face, int i, int j) const;
};

}  // namespace shadelab
