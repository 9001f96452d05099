// Lambert surface under the scene's lights, each seen as at its centre, plus constant ambient.
// C++ twin: src/lighting/lambert.cpp. Lambert 1760, RTR 4th ed. §10.6 (ambient), f = rho / pi:
//   L_o(v) = c_amb L_A + sum_k (rho / pi) E_Lk max(n.l_k, 0)
#include "scene/lights.glsl"

uniform vec3 u_albedo;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;

// Lambert 1760 (f = rho / pi): the Lambertian BRDF's share of one light.
vec3 lambertLight(Light L, vec3 p, vec3 n, vec3 albedo) {
  vec3 l;
  vec3 e = lightCentreIrradiance(L, p, n, l);
  return (albedo / PI) * e * max(dot(n, l), 0.0);
}

vec3 shade(Surface s) {
  vec3 sum = u_ambient_reflectance * u_ambient_radiance;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    sum += lambertLight(lightAt(i), s.position, s.normal, u_albedo);
  }
  return sum;
}
