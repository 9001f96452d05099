// Normalised Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. C++ twin: src/lighting/phong.cpp. RTR 3rd ed. §7.6, RTR 4th ed. §10.6:
//   L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0),
//   f = rho/pi + rho_s (s + 2)/(2 pi) max(r.l, 0)^s,  r = 2 (n.v) n - v
#include "lighting/brdf_under_lights.glsl"

uniform float u_exponent;

// Phong 1975, normalised as in Lewis 1994 (RTR 3rd ed. §7.6): at normal incidence the lobe reflects rho_s.
vec3 phongBrdf(vec3 n, vec3 v, vec3 l, vec3 albedo, vec3 specular, float exponent) {
  vec3 r = 2.0 * dot(n, v) * n - v;
  return albedo / PI + specular * ((exponent + 2.0) / (2.0 * PI)) * pow(max(dot(r, l), 0.0), exponent);
}

vec3 brdfAt(vec3 n, vec3 v, vec3 l) { return phongBrdf(n, v, l, u_albedo, u_specular, u_exponent); }

vec3 shade(Surface s) { return sumOverLights(s, u_ambient_reflectance * u_ambient_radiance); }
