// Sphere lights by the seed's formula: each sphere as at its centre, E_L = pi (r^2/d^2) L
// (r^2/d^2 capped at 1 on or inside the sphere), times the clamped cosine; it shades the sphere
// lights only (its registry row). C++ twin: src/lighting/sphere_light_seed.cpp.
// The seed (RTR 4th ed. §10.1):
//   E = sum_k pi (r_k^2 / d_k^2) L_k max(cos theta_k, 0)
#include "scene/lights.glsl"

// RTR 4th ed. §10.1: the sphere light as a point light of intensity pi r^2 L.
vec3 sphereLightSeed(Light L, vec3 p, vec3 n) {
  vec3 l;
  vec3 e = lightCentreIrradiance(L, p, n, l);
  return e * max(dot(n, l), 0.0);
}

vec3 shade(Surface s) {
  vec3 sum = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    sum += sphereLightSeed(lightAt(i), s.position, s.normal);
  }
  return sum;
}
