// Karis's representative point (Karis 2013, "Real Shading in Unreal Engine 4", "Area lights":
// "Sphere lights" and "Tube lights"): GGX specular from a sphere or tube light evaluated as a point
// light at the light's point nearest the reflected ray, its lobe widened and the energy
// renormalised; diffuse from Snyder's exact sphere irradiance (a tube: its caps by Snyder, its body
// as a thin cylinder). Or the point-light approximation: both at the centre. Inside the light,
// where neither has a meaning, the defined limit (representativePointInside). GLSL twin:
// glsl/lighting/representative_point.glsl (same names).
#include <algorithm>
#include <cmath>
#include <limits>

#include "brdf/dfg.h"
#include "brdf/ggx_microfacet.h"
#include "brdf/ltc_table.h"
#include "core/conventions.h"
#include "lighting/ggx_lights_reference.h"
#include "scene/lights/sphere.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::representative_point {

extern const char* const kFormula =
    "L_o = c_amb L_A + sum_k [rho/pi E_k + f_s(v, l_k) E_perp (n.l_k) (alpha/alpha')^2], l_k towards the sphere's point nearest "
    "r = 2 (n.v) n - v, E_perp = pi L min(R^2/d^2, 1), alpha' = min(alpha + c R/|p_k|, 1), c = 1/3 (UE4) or 1/2 (Bevy); "
    "a tube: the sphere about the segment's point nearest r, E_perp from its projected area, times alpha'/alpha'_line; "
    "inside the light: L (rho + F0 A + B), (A, B) the split sum's DFG";

namespace {

// The least alpha, the LTC fit's (a finite lobe at roughness 0).
constexpr float kMinAlpha = float(ltc::kMinAlpha);
// The DFG table for the limit inside a light: three.js's side, 32 (float, bilinear), by 24 nodes a
// dimension: within 2.6e-4 of 96 nodes (at grazing, n.v = 0.03), in a quarter of the time of
// ggx::splitSumDfg's default 48 (eval waits for it).
constexpr int kDfgSize = 32, kDfgNodes = 24;

struct Material {
  glm::vec3 albedo, f0, ambient;
  float alpha;
  bool point;  // method = "point": the light at its centre
  float widening;
  bool renormalise;
  bool limits;  // domain = "limit": the defined limits outside the method's domain (else its own values there)
};

Material materialOf(const ParamValues& p) {
  return {p.vec("albedo"), p.vec("f0"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"),
          std::max(p.real("roughness") * p.real("roughness"), kMinAlpha), p.choice("method") == "point",
          p.choice("widening") == "1/2" ? 0.5f : 1.0f / 3.0f, p.flag("renormalise"), p.choice("domain") == "limit"};
}

// The direction towards the sphere's point nearest the reflected ray r (unnormalised: its length is
// the distance), Karis 2013 eq. 11: the centre moved towards the ray by at most the radius.
glm::vec3 representativePoint(glm::vec3 toCentre, glm::vec3 r, float radius) {
  const glm::vec3 centreToRay = glm::dot(toCentre, r) * r - toCentre;
  const float len = glm::length(centreToRay);
  return toCentre + centreToRay * (len > 0.0f ? std::min(radius / len, 1.0f) : 0.0f);
}

// The point of the segment L0 + t Ld, t in [0, 1], nearest the line along r (Karis 2013, "Tube
// lights": the shortest distance, cheaper than Picott's smallest angle), from p: t = ((r.L0)(r.Ld) -
// L0.Ld) / (|Ld|^2 - (r.Ld)^2), clamped. r along the segment (or no segment): its first end.
glm::vec3 segmentPointNearestRay(glm::vec3 L0, glm::vec3 Ld, glm::vec3 r) {
  const float rd = glm::dot(r, Ld), den = glm::dot(Ld, Ld) - rd * rd;
  const float t = den > 0.0f ? std::clamp((glm::dot(r, L0) * rd - glm::dot(L0, Ld)) / den, 0.0f, 1.0f) : 0.0f;
  return L0 + t * Ld;
}

// The irradiance / L from a tube's body as a thin cylinder of radius R along L0 + s u, s in
// [0, |Ld|], above the horizon: each element has projected area 2R sin(psi) ds, psi between u and
// the direction to it, so E/L = 2R h \int (n.L) / |L|^4 ds, h the axis' distance from p
// (sin(psi) = h/|L|). With L = P + s u (P the foot of the perpendicular) and s = h tan(phi):
// (2R/h^2) [n.P (phi/2 + sin(2 phi)/4) + (n.u) h sin^2(phi)/2] between the ends, the segment first
// clipped to n.L >= 0. Karis's line form ((n.L0/|L0| + n.L1/|L1|) / (|L0||L1| + L0.L1) times |Ld|)
// leaves out sin(psi) (too bright off the tube's ends) and does not clip.
float tubeBodyIrradiance(glm::vec3 L0, glm::vec3 Ld, glm::vec3 n, float radius) {
  const float len = glm::length(Ld);
  if (!(len > 0.0f)) return 0.0f;
  const glm::vec3 u = Ld / len;
  float s0 = glm::dot(L0, u), s1 = s0 + len;
  const glm::vec3 P = L0 - s0 * u;
  const float h2 = glm::dot(P, P), h = std::sqrt(h2);
  if (!(h > 1e-4f * len)) return 0.0f;  // along the axis: the body is seen end-on (area 2R len h/|L|)
  const float a = glm::dot(n, P), b = glm::dot(n, u);
  if (b > 0.0f) s0 = std::max(s0, -a / b);
  else if (b < 0.0f) s1 = std::min(s1, -a / b);
  else if (!(a > 0.0f)) return 0.0f;
  if (!(s1 > s0)) return 0.0f;
  const float k0 = h2 + s0 * s0, k1 = h2 + s1 * s1;
  const float dPhi = std::atan2(h * (s1 - s0), h2 + s0 * s1);
  const float dSin2 = 2.0f * h * (s1 / k1 - s0 / k0);           // sin(2 phi) = 2 s h / (h^2 + s^2)
  const float dSinSq = h2 * (s1 - s0) * (s1 + s0) / (k0 * k1);  // sin^2(phi) = s^2 / (h^2 + s^2)
  return 2.0f * radius / h2 * (a * (0.5f * dPhi + 0.25f * dSin2) + 0.5f * b * h * dSinSq);
}

// Inside a sphere or tube light the light is on every side: the radiance of the whole hemisphere
// is L, so E = pi L and the specular is L times GGX's directional albedo, F0 A + B (Karis 2013,
// eq. 8: the split sum's DFG, from the lab's table at (n.v, sqrt(alpha))). Karis's point (the
// light's point nearest the ray: behind p or in front of it, as the centre falls) and his
// widening by R/d (unbounded as the radius grows) have no meaning there: this is their limit.
glm::vec3 representativePointInside(const Light& L, const Surface& s, const Material& m, const Texture2D& dfgTable) {
  const glm::vec2 ab(dfgTable.bilinear(0, dfg::tableUv(glm::dot(s.normal, s.view), std::sqrt(m.alpha), dfgTable.levels[0].width)));
  return L.emission * (m.albedo + m.f0 * ab.x + ab.y);
}

// Snyder's irradiance / L from a sphere of the given radius at toEnd from p.
float snyderTowards(glm::vec3 toEnd, glm::vec3 n, float radius) {
  const float e2 = glm::dot(toEnd, toEnd);
  return float(sphereIrradianceExact(double(radius) * radius / e2, glm::dot(n, toEnd / std::sqrt(e2))));
}

// A sphere light is a tube whose ends meet (Ld = 0): every tube term below is then exactly 0 or 1,
// so that the two agree to the bit. Karis's energy terms, accumulated as his notes say ("these
// operations can be accumulated"): the sphere's (alpha/alpha')^2 with alpha' = min(alpha + c R/|q|, 1)
// about the representative point q, then the line's alpha/alpha' in the one dimension along it,
// widened from the sphere's alpha' by c tan(theta/2), theta the angle the segment subtends:
// (alpha/alpha')^2 (alpha'/alpha'_line), GGX's anisotropic normalisation 1/(pi alpha_x alpha_y)
// with alpha_x = alpha', alpha_y = alpha'_line (Unreal's EnergyNormalization widens the line from
// the sphere's alpha in the same order). Widened from alpha instead, alpha/alpha'_line would go to 0
// with alpha where the mirror image of the tube is still its radiance (on bench area-lights' tube
// that order is nearer in relative error and neither is in display error).
glm::vec3 representativePointLight(const Light& L, const Surface& s, const Material& m, const Texture2D& dfgTable) {
  const glm::vec3 n = s.normal, v = s.view;
  const bool tube = L.kind == LightKind::Tube && L.vertices.size() == 2;
  const glm::vec3 L0 = tube ? L.vertices[0] - s.position : L.position - s.position;
  const glm::vec3 Ld = tube ? L.vertices[1] - L.vertices[0] : glm::vec3(0.0f);
  if (m.limits && insideCapsule(L0, Ld, L.radius)) return representativePointInside(L, s, m, dfgTable);
  const glm::vec3 L1 = L0 + Ld;
  const glm::vec3 toCentre = L0 + 0.5f * Ld;
  const float d2 = glm::dot(toCentre, toCentre);
  if (!(d2 > 0.0f)) return glm::vec3(0.0f);
  const glm::vec3 lc = toCentre / std::sqrt(d2);
  // E_perp = L Omega, Omega the capsule's projected area (pi R^2 + 2 R |Ld| sin psi) over d^2, as
  // tubeCentreIrradiance; at most pi.
  const float sin2 = std::min((L.radius * L.radius + 2.0f / conv::kPi * L.radius * glm::length(glm::cross(Ld, lc))) / d2, 1.0f);
  const glm::vec3 ePerp = conv::kPi * L.emission * sin2;
  if (m.point) {  // a point light at the centre
    const float nl = std::max(glm::dot(n, lc), 0.0f);
    return (m.albedo / conv::kPi + ggx::ggxSpecular(n, v, lc, m.f0, m.alpha)) * ePerp * nl;
  }
  // Diffuse: the caps (a sphere: half at each end) by Snyder, the body as a thin cylinder; with the
  // limits, at most pi (a light filling the hemisphere), which the thin cylinder passes beside a
  // thick tube.
  const float e = glm::dot(Ld, Ld) > 0.0f ? std::min(0.5f * snyderTowards(L0, n, L.radius) + 0.5f * snyderTowards(L1, n, L.radius) +
                                                         tubeBodyIrradiance(L0, Ld, n, L.radius),
                                                     m.limits ? conv::kPi : std::numeric_limits<float>::infinity())
                                          : snyderTowards(L0, n, L.radius);
  const glm::vec3 diffuse = m.albedo / conv::kPi * L.emission * e;
  const glm::vec3 r = 2.0f * glm::dot(n, v) * n - v;
  const glm::vec3 q = representativePoint(segmentPointNearestRay(L0, Ld, r), r, L.radius);
  const float dq = glm::length(q);
  if (!(dq > 0.0f)) return diffuse;
  const glm::vec3 l = q / dq;
  float norm = 1.0f;
  if (m.renormalise) {
    const float wide = std::min(m.alpha + m.widening * L.radius / dq, 1.0f);
    // tan(theta/2) = |L0 x L1| / (|L0||L1| + L0.L1): 0 when the ends meet; theta = pi on the segment.
    const float den = glm::length(L0) * glm::length(L1) + glm::dot(L0, L1);
    const float line = den > 0.0f ? std::min(wide + m.widening * glm::length(glm::cross(L0, L1)) / den, 1.0f) : 1.0f;
    norm = (m.alpha / wide) * (m.alpha / wide) * (wide / line);
  }
  return diffuse + ggx::ggxSpecular(n, v, l, m.f0, m.alpha) * ePerp * std::max(glm::dot(n, l), 0.0f) * norm;
}

const DomainCase kInsideLight{
    "inside-light",
    "the shading point is inside a sphere or tube light: Karis's representative point (in front of p or behind it, as the "
    "centre falls) and his widening by R/d (unbounded with the radius) have no meaning there; the lab returns the limit, "
    "the light on every side: L (rho + F0 A + B)",
    true};

const DomainCase kInsideMethod{
    "inside-light",
    "the shading point is inside a sphere or tube light, where Karis's representative point and his widening by R/d "
    "(or the light at its centre) have no meaning; domain = method: the method's value, marked (the limit is "
    "L (rho + F0 A + B))",
    false};

const DomainCase* domain(const ParamValues& p, const Light& L, const Surface& s) {
  if (lightPlace(L, s.position) != LightPlace::Inside) return nullptr;
  return p.choice("domain") == "limit" ? &kInsideLight : &kInsideMethod;
}

}  // namespace

Precomputed precompute(const Environment&, const ParamValues&) {
  Precomputed pre;
  pre.textures["u_dfgTable"] = dfg::table(kDfgSize, dfg::Depth::Float, kDfgNodes);
  pre.derived.insert("u_dfgTable");  // the limit's table, not Karis's representation (bytes())
  return pre;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Material m = materialOf(in.params);
  const Texture2D* dfgTable = &in.pre.texture("u_dfgTable");
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum = m.ambient;
    for (const Light& L : lights) sum += representativePointLight(L, s, m, *dfgTable);
    return sum;
  };
}

CpuShader reference(const ShadeInputs& in) {
  const Material m = materialOf(in.params);
  return lambertGgxReference(in, m.albedo, m.f0, std::sqrt(m.alpha), m.ambient);  // the same alpha
}

// Every parameter is read by the shading alone: the precompute (the DFG table of the limit
// inside a light) reads none, so it is made once, and none is unread (Technique::unreadGiven).
std::vector<ParamSpec> shadingOnly(std::vector<ParamSpec> ps) {
  for (ParamSpec& p : ps) p = p.shading();
  return ps;
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "representative-point",
      .family = "lighting",
      .question = kAreaSpecularQuestion,
      .summary = "GGX from sphere and tube lights: Karis's representative point (widened, renormalised) or the point light; diffuse: Snyder's sphere, a tube's body as a thin cylinder",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = shadingOnly(concat({ggxAreaMaterialParams(),
                        {P::choice("method", {"karis", "point"}, 0, "the light's point nearest the reflected ray (Karis 2013), or its centre as a point light"),
                         P::choice("widening", {"1/3", "1/2"}, 0, "c in alpha' = alpha + c R/d: 1/3 in Unreal's notes, 1/2 in Bevy"),
                         P::flag("renormalise", true, "scale the specular by (alpha/alpha')^2, a tube's also by alpha'/alpha'_line (Karis's energy normalisation)"),
                         P::choice("domain", {"limit", "method"}, 0,
                                   "outside the method's domain, the defined limits (inside a light: L (rho + F0 A + B); a thick "
                                   "tube's diffuse at most pi L), or the method's own values there")},
                        ambientParams()})),
      .precompute = precompute,
      .glsl = "lighting/representative_point.glsl",
      .cpu = cpuTwin,
      .tolerance = kTerminatorTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Sphere, LightKind::Tube}),
      .domain = domain};
}

}  // namespace shadelab::twin::representative_point
