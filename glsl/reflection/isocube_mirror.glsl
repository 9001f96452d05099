// Mirror reflection from an isocube (equal-area cube). C++ twin: src/reflection/isocube_mirror.cpp.
// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h):
//   L = F0 * L_cube(warp(r)): the equal-area warp of the face coordinates, then the cube hardware
#include "reflection/mirror_common.glsl"
#include "mapping/isocube.glsl"

uniform vec3 u_reflectance;
uniform int u_filter;     // FILTER_* (mirror_common.glsl)
uniform int u_taps;
uniform int u_size;          // texels per face side / map height (precompute)
uniform samplerCube u_map;   // precomputed

// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h); LOD from the reflected footprint.
vec3 isocubeMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  float lod = footprintLod(length(cross(dx, dy)), 4.0 * PI / (6.0 * float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, isocubeWarpDir(d), lod).rgb;
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return isocubeMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
