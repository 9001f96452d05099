// Lambert diffuse + GGX specular (height-correlated Smith, Schlick Fresnel) under the scene's
// lights, each seen as at its centre, plus constant ambient. C++ twin: src/lighting/ggx.cpp.
// Walter et al. 2007 (D), Heitz 2014 (V), Schlick 1994 (F), Burley 2012 (alpha = r^2), RTR 4th ed. §10.6:
//   L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0),  f = rho/pi + D(h) V(l, v) F(v.h)
#include "scene/lights.glsl"
#include "brdf/ggx.glsl"

uniform vec3 u_albedo;
uniform vec3 u_specular;
uniform float u_roughness;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;

// The BRDF: Lambert's rho/pi beside the GGX specular lobe of glsl/brdf/ggx.glsl.
vec3 ggxBrdf(vec3 n, vec3 v, vec3 l, vec3 albedo, vec3 f0, float alpha) {
  return albedo / PI + ggxSpecular(n, v, l, f0, alpha);
}

vec3 shade(Surface s) {
  float alpha = alphaFromRoughness(u_roughness);
  vec3 sum = u_ambient_reflectance * u_ambient_radiance;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    vec3 l;
    vec3 e = lightCentreIrradiance(lightAt(i), s.position, s.normal, l);
    sum += ggxBrdf(s.normal, s.view, l, u_albedo, u_specular, alpha) * e * max(dot(s.normal, l), 0.0);
  }
  return sum;
}
