// Mirror reflection from a dual paraboloid map. C++ twin: src/reflection/paraboloid_mirror.cpp.
// Heidrich & Seidel 1998, "View-independent Environment Maps":
//   L = F0 * L(u, v), (u, v) = (r_x, r_y) / (2(1 + r_z)) + 1/2 on the front half, -r_z on the back
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform bool u_filtered;
uniform int u_size;          // texels per face side / map height (precompute)
uniform sampler2D u_map;   // precomputed

// Heidrich & Seidel 1998, "View-independent Environment Maps"; LOD from the reflected footprint.
vec3 paraboloidMirror(Surface s, bool filtered) {
  Reflection rf = mirrorReflection(s, filtered);
  vec3 d = u_envFromWorld * rf.r;
  float lod = footprintLod(rf.footprint, paraboloidTexelSolidAngleAt(d, float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, paraboloidDirToUv(d), lod).rgb;
}

vec3 shade(Surface s) { return u_reflectance * paraboloidMirror(s, u_filtered); }
