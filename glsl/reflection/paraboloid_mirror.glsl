// Mirror reflection from a dual paraboloid map. C++ twin: src/reflection/paraboloid_mirror.cpp.
// Heidrich & Seidel 1998, "View-independent Environment Maps":
//   L = F0 * L(u, v), (u, v) = (r_x, r_y) / (2(1 + r_z)) + 1/2 on the front half, -r_z on the back
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform sampler2D u_map;    // precomputed

// Heidrich & Seidel 1998, "View-independent Environment Maps"; LOD from the reflected footprint.
vec3 paraboloidMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, paraboloidDirToUv(d), paraboloidTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return paraboloidMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
