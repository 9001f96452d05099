// Sphere lights, exact: the irradiance of each sphere's visible cap, clipped by the horizon,
// in closed form; it shades the sphere lights only (its registry row).
// C++ twin: src/lighting/sphere_light_exact.cpp. Snyder 1996; Frostbite 2014 §4.7.2:
//   E = L pi sin^2(s) cos(t)   if cos^2(t) > sin^2(s), else
//   E = L [(cos(t) acos(y) - x sin(t) sqrt(1 - y^2)) sin^2(s) + atan(sin(t) sqrt(1 - y^2) / x)],
//   sin^2(s) = r^2/d^2, x = sqrt(1/sin^2(s) - 1), y = -x cos(t)/sin(t)
#include "scene/lights.glsl"

// Snyder 1996, Frostbite 2014 §4.7.2: one sphere light (inside it: pi L).
vec3 sphereLightExact(Light L, vec3 p, vec3 n) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  float r2 = L.radius * L.radius;
  if (d2 <= 0.0) return r2 > 0.0 ? PI * L.emission : vec3(0.0);
  return L.emission * sphereIrradianceExact(r2 / d2, dot(n, toLight) / sqrt(d2));
}

vec3 shade(Surface s) {
  vec3 sum = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    sum += sphereLightExact(lightAt(i), s.position, s.normal);
  }
  return sum;
}
