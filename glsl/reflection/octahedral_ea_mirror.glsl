// Mirror reflection from an equal-area octahedral map. C++ twin: src/reflection/octahedral_ea_mirror.cpp.
// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD":
//   L = F0 * L(u, v), r = sqrt(1 - |r_y|), |v| = 2 r phi / pi, |u| = r - |v|, phi = atan(|r_z|, |r_x|)
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform int u_filter;     // FILTER_* (mirror_common.glsl)
uniform int u_taps;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD"; LOD from the reflected footprint.
vec3 octahedralEqualAreaMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  float lod = footprintLod(length(cross(dx, dy)), 4.0 * PI / (float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, octahedralEqualAreaDirToUv(d), lod).rgb;
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return octahedralEqualAreaMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
