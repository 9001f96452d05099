// Karis's representative point (Karis 2013, "Real Shading in Unreal Engine 4"): GGX specular from
// sphere lights at the sphere's point nearest the reflected ray, widened and renormalised; diffuse
// from Snyder's exact irradiance; or the point-light approximation. C++ twin:
// src/lighting/representative_point.cpp.
//   L_o = c_amb L_A + sum_k [rho/pi E_k + f_s(v, l_k) E_perp (n.l_k) (alpha/alpha')^2],
//   E_perp = pi L min(R^2/d^2, 1), alpha' = min(alpha + c R/|p_k|, 1), c = 1/3 (UE4) or 1/2 (Bevy)
#include "scene/lights.glsl"
#include "brdf/ggx.glsl"

uniform vec3 u_albedo;
uniform vec3 u_f0;
uniform float u_roughness;
uniform int u_method;      // 0 Karis, 1 point
uniform int u_widening;    // c = 1/3 or 1/2
uniform bool u_renormalise;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;

// Karis 2013 eq. 11: the centre moved towards the reflected ray by at most the radius.
vec3 representativePoint(vec3 toCentre, vec3 r, float radius) {
  vec3 centreToRay = dot(toCentre, r) * r - toCentre;
  float len = length(centreToRay);
  return toCentre + centreToRay * (len > 0.0 ? min(radius / len, 1.0) : 0.0);
}

vec3 representativePointLight(Light L, Surface s, float alpha) {
  vec3 n = s.normal, v = s.view;
  vec3 toCentre = L.position - s.position;
  float d2 = dot(toCentre, toCentre);
  if (!(d2 > 0.0)) return vec3(0.0);
  float sin2 = min(L.radius * L.radius / d2, 1.0);
  vec3 ePerp = PI * L.emission * sin2;
  vec3 lc = toCentre / sqrt(d2);
  if (u_method == 1) {
    float nl = max(dot(n, lc), 0.0);
    return (u_albedo / PI + ggxSpecular(n, v, lc, u_f0, alpha)) * ePerp * nl;
  }
  vec3 diffuse = u_albedo / PI * L.emission * sphereIrradianceExact(L.radius * L.radius / d2, dot(n, lc));
  vec3 r = 2.0 * dot(n, v) * n - v;
  vec3 q = representativePoint(toCentre, r, L.radius);
  float dq = length(q);
  if (!(dq > 0.0)) return diffuse;
  vec3 l = q / dq;
  float norm = 1.0;
  if (u_renormalise) {
    float c = u_widening == 0 ? 1.0 / 3.0 : 0.5;
    float wide = min(alpha + c * L.radius / dq, 1.0);
    norm = (alpha / wide) * (alpha / wide);
  }
  return diffuse + ggxSpecular(n, v, l, u_f0, alpha) * ePerp * max(dot(n, l), 0.0) * norm;
}

vec3 shade(Surface s) {
  float alpha = max(u_roughness * u_roughness, 1e-4);  // kMinAlpha in the twin
  vec3 sum = u_ambient_reflectance * u_ambient_radiance;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    sum += representativePointLight(lightAt(i), s, alpha);
  }
  return sum;
}
