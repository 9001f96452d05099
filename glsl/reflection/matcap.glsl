// Matcap (Sloan et al. 2001, "The Lit Sphere"): the sphere map as a picture of a lit sphere,
// looked up by the view-space normal. C++ twin: src/reflection/matcap.cpp.
//   L = tint * M(1/2 + n_v.x / 2, 1/2 - n_v.y / 2), n_v = the normal in the pixel's view frame (x right, y up, z to the eye)
#include "common/texture.glsl"

uniform vec3 u_tint;
uniform int u_matcap;       // which image (precompute)
uniform sampler2D u_map;    // the matcap (precompute)

// The pixel's view frame (z to the eye, x = up x z, y = z x x), not the camera's: the
// lookup stays right off the image's centre (a ray's own frame, no perspective stretch).
vec2 matcapUv(vec3 n, vec3 view) {
  vec3 z = normalize(view);
  vec3 x = cross(vec3(0.0, 1.0, 0.0), z);
  if (dot(x, x) < 1e-10) x = cross(vec3(0.0, 0.0, 1.0), z);
  x = normalize(x);
  vec3 y = cross(z, x);
  return vec2(0.5 + 0.5 * dot(n, x), 0.5 - 0.5 * dot(n, y));
}

vec3 shade(Surface s) { return u_tint * textureLod(u_map, matcapUv(s.normal, s.view), 0.0).rgb; }
