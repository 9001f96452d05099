// Mirror reflection from an equal-area octahedral map. C++ twin: src/reflection/octahedral_ea_mirror.cpp.
// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD":
//   L = F0 * L(u, v), r = sqrt(1 - |r_y|), |v| = 2 r phi / pi, |u| = r - |v|, phi = atan(|r_z|, |r_x|)
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform sampler2D u_map;    // precomputed

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD"; LOD from the reflected footprint.
vec3 octahedralEqualAreaMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, octahedralEqualAreaDirToUv(d), octahedralEqualAreaTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return octahedralEqualAreaMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
