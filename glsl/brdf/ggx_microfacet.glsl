// GGX (Trowbridge-Reitz) microfacet specular. C++ twin: src/brdf/ggx_microfacet.h (same names; the sampling
// helpers are CPU only). n, v, l unit, away from the surface; alpha = roughness^2.
#include "common/constants.glsl"

float alphaFromRoughness(float roughness) { return roughness * roughness; }

// Walter et al. 2007, eq. 33: D(h) = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2).
float ggxD(float nh, float alpha) {
  if (!(nh > 0.0)) return 0.0;
  float a2 = alpha * alpha;
  float t = nh * nh * (a2 - 1.0) + 1.0;
  return a2 / (PI * t * t);
}

// The same D from n.h and sin^2 theta_h = |n x h|^2, without the cancellation of 1 - (n.h)^2.
float ggxDFromSin2(float nh, float sin2, float alpha) {
  if (!(nh > 0.0)) return 0.0;
  float a2 = alpha * alpha;
  float t = sin2 + a2 * nh * nh;
  return a2 / (PI * t * t);
}

// Height-correlated Smith visibility V = G2 / (4 n.l n.v) (Heitz 2014, eq. 99).
float smithVisibility(float nl, float nv, float alpha) {
  if (!(nl > 0.0) || !(nv > 0.0)) return 0.0;
  float a2 = alpha * alpha;
  float gv = nl * sqrt(nv * nv * (1.0 - a2) + a2);
  float gl = nv * sqrt(nl * nl * (1.0 - a2) + a2);
  return 0.5 / (gv + gl);
}

// Schlick 1994: F = F0 + (1 - F0)(1 - v.h)^5.
vec3 fresnelSchlick(vec3 f0, float vh) {
  float x = clamp(1.0 - vh, 0.0, 1.0);
  float x2 = x * x;
  return f0 + (vec3(1.0) - f0) * (x2 * x2 * x);
}

// f_s(v, l) = D(h) V(l, v) F(v.h), without the cosine n.l; 0 below either horizon.
vec3 ggxSpecular(vec3 n, vec3 v, vec3 l, vec3 f0, float alpha) {
  float nl = dot(n, l);
  float nv = dot(n, v);
  if (!(nl > 0.0) || !(nv > 0.0)) return vec3(0.0);
  vec3 hv = v + l;
  float len = length(hv);
  if (!(len > 1e-12)) return vec3(0.0);
  vec3 h = hv / len;
  vec3 c = cross(n, h);
  return ggxDFromSin2(dot(n, h), dot(c, c), alpha) * smithVisibility(nl, nv, alpha) * fresnelSchlick(f0, dot(v, h));
}
