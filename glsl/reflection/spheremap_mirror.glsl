// Mirror reflection from a sphere map made for one view. C++ twin: src/reflection/spheremap_mirror.cpp.
// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP:
//   L = F0 * L(s, t), m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2), (s, t) = (r_x/m + 1/2, r_y/m + 1/2), r in the map's view frame
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_reflectance;
uniform bool u_filtered;
uniform int u_size;          // texels per face side / map height (precompute)
uniform vec3 u_view;        // the view the map was made for (precompute)
uniform vec3 u_mapFrameX;   // precomputed frame of that view
uniform vec3 u_mapFrameY;
uniform vec3 u_mapFrameZ;
uniform sampler2D u_map;   // precomputed

// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP; LOD from the reflected footprint.
vec3 sphereMapMirror(Surface s, bool filtered) {
  Reflection rf = mirrorReflection(s, filtered);
  vec3 d = transpose(mat3(u_mapFrameX, u_mapFrameY, u_mapFrameZ)) * (u_envFromWorld * rf.r);
  float lod = footprintLod(rf.footprint, 16.0 / (float(u_size) * float(u_size)), u_mapMaxLevel);
  return textureLod(u_map, sphereMapDirToUv(d), lod).rgb;
}

vec3 shade(Surface s) { return u_reflectance * sphereMapMirror(s, u_filtered); }
