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

// Jacobian of equirectDirToUv applied to dd (unit d): no wrap at phi = +-pi, so no mip line
// at the seam, and no atan. |du| capped at 1/2, the most a finite difference can give.
vec2 equirectUvDifferential(vec3 d, vec3 dd) {
  float rho2 = max(d.x * d.x + d.z * d.z, 1e-12);
  float rho = sqrt(rho2);
  float du = (-d.z * dd.x + d.x * dd.z) / (2.0 * PI * rho2);
  float dv = (d.y * (d.x * dd.x + d.z * dd.z) / rho - rho * dd.y) / PI;
  return vec2(clamp(du, -0.5, 0.5), dv);
}
