// Isocube: a cube map whose texels all subtend the same solid angle, looked up through the cube
// hardware after a warp of the face coordinates (the idea of Wan, Wong & Leung 2007, "Isocube:
// Exploiting the Cubemap Hardware", IEEE TVCG 13(4)). The paper's own formulas were not at hand,
// so this is an exactly equal-area warp built per face by the inverse-CDF construction (Arvo
// 2001, "Stratified sampling of 2-manifolds"): with the face point (x, y) in [-1, 1]^2 and the
// solid-angle density (1 + x^2 + y^2)^(-3/2),
//   X = atan(x / sqrt(2 + x^2)) / (pi / 6),  Y = y sqrt(2 + x^2) / sqrt(1 + x^2 + y^2).
// It maps face edges to face edges, but is not symmetric in x and y, so along some cube edges the
// two faces' texel rows do not line up (seamless filtering then blends texels up to ~4% of a face
// apart). GLSL twin: glsl/mapping/isocube.glsl.
#pragma once
#include <glm/glm.hpp>

namespace shadelab::mapping {

glm::vec2 isocubeWarp(glm::vec2 faceXY);    // cube face coords -> equal-area coords
glm::vec2 isocubeUnwarp(glm::vec2 warped);  // and back
// Direction -> the direction whose plain cube lookup lands on the isocube texel (same face).
glm::vec3 isocubeWarpDir(glm::vec3 d);
glm::vec3 isocubeUnwarpDir(glm::vec3 w);
// Every texel of an n x n face: 4 pi / (6 n^2); the same where any direction lands (footprint
// LOD; twin in isocube.glsl).
double isocubeTexelSolidAngle(int i, int j, int n);
float isocubeTexelSolidAngleAt(glm::vec3 d, float n);

glm::vec2 isocubeFacesDirToUv(glm::vec3 d);  // 6n x n face list, warped
bool isocubeFacesUvToDir(glm::vec2 uv, glm::vec3& d);

}  // namespace shadelab::mapping
