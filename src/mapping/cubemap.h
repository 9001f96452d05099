// Cube map layouts on GL's face table (core/cube_texture.h: cubeDirToFace). Texel solid angle:
// Sloan/Driscoll area formula on the unit-distance face.
// GLSL twin: glsl/mapping/cubemap.glsl (the GPU samples a GL cube texture, seamless).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/cube_texture.h"

namespace shadelab::mapping {

// Solid angle of texel (i, j) of an n x n face: A(x0,y0) - A(x0,y1) - A(x1,y0) + A(x1,y1),
// A(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)).
double cubeTexelSolidAngle(int i, int j, int n);
// The same of the face rectangle [x0, x1] x [y0, y1] in face coordinates.
double cubeRectSolidAngle(double x0, double x1, double y0, double y1);
// About (2/n)^2 / (1 + x^2 + y^2)^(3/2) where d lands (footprint LOD); twin in cubemap.glsl.
float cubeTexelSolidAngleAt(glm::vec3 d, float n);

// Face-list atlas: the six faces side by side (6n x n), face f at u in [f/6, (f+1)/6).
glm::vec2 cubeFacesDirToUv(glm::vec3 d);
bool cubeFacesUvToDir(glm::vec2 uv, glm::vec3& d);
// Horizontal cross (4n x 3n): +Y above, -X +Z +X -X... in the row: -X, +Z, +X, -Z; -Y below.
glm::vec2 cubeCrossDirToUv(glm::vec3 d);
bool cubeCrossUvToDir(glm::vec2 uv, glm::vec3& d);
double cubeCrossTexelSolidAngle(int i, int j, int w, int h);

}  // namespace shadelab::mapping
