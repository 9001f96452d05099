// Lambert diffuse + GGX specular (height-correlated Smith, Schlick Fresnel) under the scene's
// lights, each seen as at its centre, plus constant ambient. C++ twin: src/lighting/ggx.cpp.
// Walter et al. 2007 (D), Heitz 2014 (V), Schlick 1994 (F), Burley 2012 (alpha = r^2), RTR 4th ed. §10.6:
//   L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0),  f = rho/pi + D(h) V(l, v) F(v.h)
#include "lighting/brdf_under_lights.glsl"
#include "brdf/ggx_microfacet.glsl"

uniform float u_roughness;

// The BRDF: Lambert's rho/pi beside the GGX specular lobe of glsl/brdf/ggx_microfacet.glsl.
vec3 ggxBrdf(vec3 n, vec3 v, vec3 l, vec3 albedo, vec3 f0, float alpha) {
  return albedo / PI + ggxSpecular(n, v, l, f0, alpha);
}

vec3 brdfAt(vec3 n, vec3 v, vec3 l) { return ggxBrdf(n, v, l, u_albedo, u_specular, alphaFromRoughness(u_roughness)); }

vec3 shade(Surface s) { return sumOverLights(s, u_ambient_reflectance * u_ambient_radiance); }
