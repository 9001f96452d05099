// Normalised Blinn-Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. C++ twin: src/lighting/blinn_phong.cpp. RTR 3rd ed. §7.6, RTR 4th ed. §10.6:
//   L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0),
//   f = rho/pi + rho_s (s + 8)/(8 pi) max(n.h, 0)^s,  h = (l + v) / |l + v|
#include "lighting/brdf_under_lights.glsl"

uniform float u_exponent;

// Blinn 1977, normalised as in RTR 3rd ed. §7.6: (s + 8)/(8 pi).
vec3 blinnPhongBrdf(vec3 n, vec3 v, vec3 l, vec3 albedo, vec3 specular, float exponent) {
  vec3 hv = l + v;
  float len = length(hv);
  float nh = len > 1e-12 ? max(dot(n, hv / len), 0.0) : 0.0;  // l = -v: no half vector
  return albedo / PI + specular * ((exponent + 8.0) / (8.0 * PI)) * pow(nh, exponent);
}

vec3 brdfAt(vec3 n, vec3 v, vec3 l) { return blinnPhongBrdf(n, v, l, u_albedo, u_specular, u_exponent); }

vec3 shade(Surface s) { return sumOverLights(s, u_ambient_reflectance * u_ambient_radiance); }
