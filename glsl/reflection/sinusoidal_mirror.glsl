// Mirror reflection from a sinusoidal equal-area map. C++ twin: src/reflection/sinusoidal_mirror.cpp.
// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection):
//   L = F0 * L(x, y), x = (lambda - lambda0) cos(phi), y = phi
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform sampler2D u_map;    // precomputed

// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection); LOD from the reflected footprint.
vec3 sinusoidalMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, sinusoidalDirToUv(d), sinusoidalTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return sinusoidalMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
