// Mirror reflection from an octahedral map. C++ twin: src/reflection/octahedral_mirror.cpp.
// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps":
//   L = F0 * L(p), p = r.xz / (|r_x| + |r_y| + |r_z|) (+Y at the centre), the lower half folded out
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform int u_filter;     // FILTER_* (mirror_common.glsl)
uniform int u_taps;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps"; LOD from the reflected footprint.
vec3 octahedralMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  float lod = footprintLod(length(cross(dx, dy)), octahedralTexelSolidAngleAt(d, float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, octahedralDirToUv(d), lod).rgb;
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return octahedralMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
