// Equirectangular (latitude-longitude) map, Blinn & Newell 1976. C++ twin: src/mapping/equirect.cpp.
// Seed form: rho = arccos(-r_z), phi = atan2(r_y, r_x) (Z-up); in our axes (+Y up, -Z forward):
// v = arccos(r_y) / pi, u = 0.5 + atan2(r_x, -r_z) / (2 pi).
#include "common/constants.glsl"

vec2 equirectDirToUv(vec3 d) {
  // arccos(y) as atan(|xz|, y): well conditioned at the poles, and more accurate on llvmpipe.
  float theta = atan(sqrt(d.x * d.x + d.z * d.z), d.y);
  float phi = atan(d.x, -d.z);
  return vec2(0.5 + phi / (2.0 * PI), theta / PI);
}

vec3 equirectUvToDir(vec2 uv) {
  float phi = (uv.x - 0.5) * 2.0 * PI;
  float theta = uv.y * PI;
  float s = sin(theta);
  return vec3(s * sin(phi), cos(theta), -s * cos(phi));
}

// The u wrap at phi = +-pi undone, so the seam gets the LOD of its neighbours (no mip line).
vec2 equirectUvDelta(vec3 from, vec3 to) {
  vec2 d = equirectDirToUv(to) - equirectDirToUv(from);
  d.x -= floor(d.x + 0.5);
  return d;
}
