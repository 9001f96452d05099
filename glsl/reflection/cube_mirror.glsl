// Mirror reflection from a cube map. C++ twin: src/reflection/cube_mirror.cpp.
// Greene 1986, "Environment Mapping and Other Applications of World Projections"; GL cube maps:
//   L = F0 * L_cube(r), r = 2(n.v)n - v; face = major axis of r, (s, t) = ((sc/|ma| + 1)/2, (tc/|ma| + 1)/2)
#include "reflection/mirror_common.glsl"
#include "mapping/cubemap.glsl"

uniform samplerCube u_map;   // precomputed

// Greene 1986, "Environment Mapping and Other Applications of World Projections"; GL cube maps; LOD from the reflected footprint.
vec3 cubeMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, d, cubeTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return cubeMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
