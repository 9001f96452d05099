// Mirror reflection from an isocube (equal-area cube). C++ twin: src/reflection/isocube_mirror.cpp.
// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h):
//   L = F0 * L_cube(warp(r)): the equal-area warp of the face coordinates, then the cube hardware
#include "reflection/mirror_common.glsl"
#include "mapping/isocube.glsl"

uniform samplerCube u_map;   // precomputed

// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h); LOD from the reflected footprint.
vec3 isocubeMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, isocubeWarpDir(d), isocubeTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return isocubeMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
