// Mirror reflection from a sphere map made for one view. C++ twin: src/reflection/spheremap_mirror.cpp.
// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP:
//   L = F0 * L(s, t), m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2), (s, t) = (r_x/m + 1/2, r_y/m + 1/2), r in the map's view frame
#include "reflection/mirror_common.glsl"
#include "mapping/sphere2d.glsl"

uniform vec3 u_view;        // the view the map was made for (precompute)
uniform vec3 u_mapFrameX;   // precomputed frame of that view
uniform vec3 u_mapFrameY;
uniform vec3 u_mapFrameZ;
uniform sampler2D u_map;    // precomputed

// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP; LOD from the reflected footprint.
vec3 sphereMapMirror(vec3 r, vec3 dx, vec3 dy) {
  vec3 d = transpose(mat3(u_mapFrameX, u_mapFrameY, u_mapFrameZ)) * (u_envFromWorld * r);
  return mapMirror(u_map, sphereMapDirToUv(d), sphereMapTexelSolidAngleAt(d, float(u_size)), dx, dy);
}

vec3 mirrorLookup(vec3 r, vec3 dx, vec3 dy) { return sphereMapMirror(r, dx, dy); }

vec3 shade(Surface s) { return u_reflectance * filteredMirror(s, u_filter, u_taps); }
