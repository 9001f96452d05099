// Isocube warp: a direction -> the direction whose plain cube lookup finds its equal-area texel.
// C++ twin: src/mapping/isocube.cpp (construction and citation there).
#include "common/constants.glsl"

vec2 isocubeWarp(vec2 p) {
  float X = atan(p.x / sqrt(2.0 + p.x * p.x)) / (PI / 6.0);
  float Y = p.y * sqrt(2.0 + p.x * p.x) / sqrt(1.0 + p.x * p.x + p.y * p.y);
  return vec2(X, Y);
}

// GL's face selection (Table 8.19), the warp, and back to a direction on the same face.
vec3 isocubeWarpDir(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) {
    vec2 w = isocubeWarp(vec2(d.x >= 0.0 ? -d.z : d.z, -d.y) / a.x);
    return d.x >= 0.0 ? vec3(1.0, -w.y, -w.x) : vec3(-1.0, -w.y, w.x);
  }
  if (a.y >= a.z) {
    vec2 w = isocubeWarp(vec2(d.x, d.y >= 0.0 ? d.z : -d.z) / a.y);
    return d.y >= 0.0 ? vec3(w.x, 1.0, w.y) : vec3(w.x, -1.0, -w.y);
  }
  vec2 w = isocubeWarp(vec2(d.z >= 0.0 ? d.x : -d.x, -d.y) / a.z);
  return d.z >= 0.0 ? vec3(w.x, -w.y, 1.0) : vec3(-w.x, -w.y, -1.0);
}

// Every texel: 4 pi / (6 n^2) (isocubeTexelSolidAngleAt in isocube.h).
float isocubeTexelSolidAngleAt(vec3 d, float n) { return 4.0 * PI / (6.0 * n * n); }
