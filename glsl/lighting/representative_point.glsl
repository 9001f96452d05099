// Karis's representative point (Karis 2013, "Real Shading in Unreal Engine 4", "Sphere lights" and
// "Tube lights"): GGX specular from sphere and tube lights at the light's point nearest the
// reflected ray, widened and renormalised; diffuse from Snyder's exact irradiance (a tube: its caps
// by Snyder, its body as a thin cylinder); or the point-light approximation; inside the light,
// the defined limit. C++ twin: src/lighting/representative_point.cpp.
//   L_o = c_amb L_A + sum_k [rho/pi E_k + f_s(v, l_k) E_perp (n.l_k) (alpha/alpha')^2],
//   E_perp = pi L min(R^2/d^2, 1), alpha' = min(alpha + c R/|p_k|, 1), c = 1/3 (UE4) or 1/2 (Bevy);
//   a tube: the sphere about the segment's point nearest r, E_perp from its projected area, times alpha'/alpha'_line;
//   inside the light: L (rho + F0 A + B), (A, B) the split sum's DFG
#include "scene/lights.glsl"
#include "brdf/ggx_microfacet.glsl"
#include "brdf/dfg.glsl"

uniform vec3 u_albedo;
uniform vec3 u_f0;
uniform float u_roughness;
uniform int u_method;      // METHOD_KARIS or METHOD_POINT (technique/choices.glsl)
uniform int u_widening;    // WIDENING_1_3 or WIDENING_1_2: c = 1/3 or 1/2
uniform bool u_renormalise;
uniform int u_domain;      // DOMAIN_LIMIT (the defined limits outside the method's domain) or DOMAIN_METHOD
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;
uniform sampler2D u_dfgTable;  // precomputed (A, B) over (n.v, roughness)

// Karis 2013 eq. 11: the centre moved towards the reflected ray by at most the radius.
vec3 representativePoint(vec3 toCentre, vec3 r, float radius) {
  vec3 centreToRay = dot(toCentre, r) * r - toCentre;
  float len = length(centreToRay);
  return toCentre + centreToRay * (len > 0.0 ? min(radius / len, 1.0) : 0.0);
}

// Karis 2013, "Tube lights": the segment's point nearest the line along r (shortest distance).
vec3 segmentPointNearestRay(vec3 L0, vec3 Ld, vec3 r) {
  float rd = dot(r, Ld);
  float den = dot(Ld, Ld) - rd * rd;
  float t = den > 0.0 ? clamp((dot(r, L0) * rd - dot(L0, Ld)) / den, 0.0, 1.0) : 0.0;
  return L0 + t * Ld;
}

// The body as a thin cylinder, clipped to the horizon (the twin derives it).
float tubeBodyIrradiance(vec3 L0, vec3 Ld, vec3 n, float radius) {
  float len = length(Ld);
  if (!(len > 0.0)) return 0.0;
  vec3 u = Ld / len;
  float s0 = dot(L0, u);
  float s1 = s0 + len;
  vec3 P = L0 - s0 * u;
  float h2 = dot(P, P);
  float h = sqrt(h2);
  if (!(h > 1e-4 * len)) return 0.0;
  float a = dot(n, P);
  float b = dot(n, u);
  if (b > 0.0) s0 = max(s0, -a / b);
  else if (b < 0.0) s1 = min(s1, -a / b);
  else if (!(a > 0.0)) return 0.0;
  if (!(s1 > s0)) return 0.0;
  float k0 = h2 + s0 * s0;
  float k1 = h2 + s1 * s1;
  float dPhi = atan2Accurate(h * (s1 - s0), h2 + s0 * s1);
  float dSin2 = 2.0 * h * (s1 / k1 - s0 / k0);
  float dSinSq = h2 * (s1 - s0) * (s1 + s0) / (k0 * k1);
  return 2.0 * radius / h2 * (a * (0.5 * dPhi + 0.25 * dSin2) + 0.5 * b * h * dSinSq);
}

// Inside the light: E = pi L and the specular L (F0 A + B), the DFG at (n.v, sqrt(alpha)) (the twin
// says why).
vec3 representativePointInside(Light L, Surface s, float alpha) {
  vec2 ab = textureLod(u_dfgTable, dfgTableUv(dot(s.normal, s.view), sqrt(alpha), vec2(textureSize(u_dfgTable, 0))), 0.0).rg;
  return L.emission * (u_albedo + u_f0 * ab.x + ab.y);
}

// Snyder's irradiance / L from a sphere of the given radius at toEnd from p.
float snyderTowards(vec3 toEnd, vec3 n, float radius) {
  float e2 = dot(toEnd, toEnd);
  return sphereIrradianceExact(radius * radius / e2, dot(n, toEnd / sqrt(e2)));
}

// A sphere is a tube whose ends meet; the energy terms as the twin accumulates them.
vec3 representativePointLight(Light L, Surface s, float alpha) {
  vec3 n = s.normal, v = s.view;
  bool tube = L.kind == LIGHT_TUBE && L.vertexCount == 2;
  vec3 L0 = tube ? lightVertex(L, 0) - s.position : L.position - s.position;
  vec3 Ld = tube ? lightVertex(L, 1) - lightVertex(L, 0) : vec3(0.0);
  if (u_domain == DOMAIN_LIMIT && insideCapsule(L0, Ld, L.radius)) return representativePointInside(L, s, alpha);
  vec3 L1 = L0 + Ld;
  vec3 toCentre = L0 + 0.5 * Ld;
  float d2 = dot(toCentre, toCentre);
  if (!(d2 > 0.0)) return vec3(0.0);
  vec3 lc = toCentre / sqrt(d2);
  float sin2 = min((L.radius * L.radius + 2.0 / PI * L.radius * length(cross(Ld, lc))) / d2, 1.0);
  vec3 ePerp = PI * L.emission * sin2;
  if (u_method == METHOD_POINT) {
    float nl = max(dot(n, lc), 0.0);
    return (u_albedo / PI + ggxSpecular(n, v, lc, u_f0, alpha)) * ePerp * nl;
  }
  float e = dot(Ld, Ld) > 0.0
                ? min(0.5 * snyderTowards(L0, n, L.radius) + 0.5 * snyderTowards(L1, n, L.radius) + tubeBodyIrradiance(L0, Ld, n, L.radius),
                      u_domain == DOMAIN_LIMIT ? PI : 3.0e38)
                : snyderTowards(L0, n, L.radius);
  vec3 diffuse = u_albedo / PI * L.emission * e;
  vec3 r = 2.0 * dot(n, v) * n - v;
  vec3 q = representativePoint(segmentPointNearestRay(L0, Ld, r), r, L.radius);
  float dq = length(q);
  if (!(dq > 0.0)) return diffuse;
  vec3 l = q / dq;
  float norm = 1.0;
  if (u_renormalise) {
    float c = u_widening == WIDENING_1_2 ? 0.5 : 1.0 / 3.0;
    float wide = min(alpha + c * L.radius / dq, 1.0);
    float den = length(L0) * length(L1) + dot(L0, L1);
    float line = den > 0.0 ? min(wide + c * length(cross(L0, L1)) / den, 1.0) : 1.0;
    norm = (alpha / wide) * (alpha / wide) * (wide / line);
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
