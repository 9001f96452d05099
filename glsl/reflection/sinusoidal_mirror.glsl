// Mirror reflection from a sinusoidal equal-area map. C++ twin: src/reflection/sinusoidal_mirror.cpp.
// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection):
//   L = F0 * L(x, y), x = (lambda - lambda0) cos(phi), y = phi
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform int u_filter;     // FILTER_* (mirror_common.glsl)
uniform int u_taps;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection); LOD from the reflected footprint.
vec3 sinusoidalMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  float lod = footprintLod(length(cross(dx, dy)), PI * PI / (float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, sinusoidalDirToUv(d), lod).rgb;
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return sinusoidalMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
