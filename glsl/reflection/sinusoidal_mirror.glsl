// Mirror reflection from a sinusoidal equal-area map. C++ twin: src/reflection/sinusoidal_mirror.cpp.
// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection):
//   L = F0 * L(x, y), x = (lambda - lambda0) cos(phi), y = phi
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform bool u_filtered;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection); LOD from the reflected footprint.
vec3 sinusoidalMirror(Surface s, bool filtered) {
  Reflection rf = mirrorReflection(s, filtered);
  vec3 d = u_envFromWorld * rf.r;
  float lod = footprintLod(rf.footprint, PI * PI / (float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, sinusoidalDirToUv(d), lod).rgb;
}

vec3 shade(Surface s) { return u_reflectance * sinusoidalMirror(s, u_filtered); }
