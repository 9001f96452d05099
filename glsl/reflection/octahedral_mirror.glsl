// Mirror reflection from an octahedral map. C++ twin: src/reflection/octahedral_mirror.cpp.
// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps":
//   L = F0 * L(p), p = r.xz / (|r_x| + |r_y| + |r_z|) (+Y at the centre), the lower half folded out
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform sampler2D u_map;    // precomputed

// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps"; LOD from the reflected footprint.
vec3 octahedralMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = u_envFromWorld * r;
  return mapMirror(u_map, octahedralDirToUv(d), octahedralTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return octahedralMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
