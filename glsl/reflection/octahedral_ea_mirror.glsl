// Mirror reflection from an equal-area octahedral map. C++ twin: src/reflection/octahedral_ea_mirror.cpp.
// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD":
//   L = F0 * L(u, v), r = sqrt(1 - |r_y|), |v| = 2 r phi / pi, |u| = r - |v|, phi = atan(|r_z|, |r_x|)
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform bool u_filtered;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD"; LOD from the reflected footprint.
vec3 octahedralEqualAreaMirror(Surface s, bool filtered) {
  Reflection rf = mirrorReflection(s, filtered);
  vec3 d = u_envFromWorld * rf.r;
  float lod = footprintLod(rf.footprint, 4.0 * PI / (float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, octahedralEqualAreaDirToUv(d), lod).rgb;
}

vec3 shade(Surface s) { return u_reflectance * octahedralEqualAreaMirror(s, u_filtered); }
