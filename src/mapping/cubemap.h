// Cube map, GL convention (OpenGL 4.6 §8.13, Table 8.19): faces +X, -X, +Y, -Y, +Z, -Z; the major
// axis picks the face, (s, t) = ((sc / |ma| + 1) / 2, (tc / |ma| + 1) / 2), t = 0 is the face's
// top row. Texel solid angle: Sloan/Driscoll area formula on the unit-distance face.
// GLSL twin: glsl/mapping/cubemap.glsl (the GPU samples a GL cube texture, seamless).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/texture.h"

namespace shadelab::cube {

struct FaceCoord {
  int face;      // 0..5 = +X, -X, +Y, -Y, +Z, -Z
  glm::vec2 st;  // [0, 1]^2
};
FaceCoord cubeDirToFace(glm::vec3 d);
// Direction (not normalised) through face coordinates sc, tc in [-1, 1] (beyond, for seams).
glm::vec3 cubeFaceToDir(int face, float sc, float tc);
// Solid angle of texel (i, j) of an n x n face: A(x0,y0) - A(x0,y1) - A(x1,y0) + A(x1,y1),
// A(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)).
double cubeTexelSolidAngle(int i, int j, int n);
// About (2/n)^2 / (1 + x^2 + y^2)^(3/2) where d lands (footprint LOD); twin in cubemap.glsl.
float cubeTexelSolidAngleAt(glm::vec3 d, float n);

// Face-list atlas: the six faces side by side (6n x n), face f at u in [f/6, (f+1)/6).
glm::vec2 cubeFacesDirToUv(glm::vec3 d);
bool cubeFacesUvToDir(glm::vec2 uv, glm::vec3& d);
// Horizontal cross (4n x 3n): +Y above, -X +Z +X -X... in the row: -X, +Z, +X, -Z; -Y below.
glm::vec2 cubeCrossDirToUv(glm::vec3 d);
bool cubeCrossUvToDir(glm::vec2 uv, glm::vec3& d);
double cubeCrossTexelSolidAngle(int i, int j, int w, int h);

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

}  // namespace shadelab::cube
