// Mirror reflection from an octahedral map. C++ twin: src/reflection/octahedral_mirror.cpp.
// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps":
//   L = F0 * L(p), p = r.xz / (|r_x| + |r_y| + |r_z|) (+Y at the centre), the lower half folded out
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform bool u_filtered;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps"; LOD from the reflected footprint.
vec3 octahedralMirror(Surface s, bool filtered) {
  Reflection rf = mirrorReflection(s, filtered);
  vec3 d = u_envFromWorld * rf.r;
  float lod = footprintLod(rf.footprint, octahedralTexelSolidAngleAt(d, float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, octahedralDirToUv(d), lod).rgb;
}

vec3 shade(Surface s) { return u_reflectance * octahedralMirror(s, u_filtered); }
