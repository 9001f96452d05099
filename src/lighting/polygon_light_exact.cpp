// Rect and polygon lights, exact: Lambert's edge formula over each light's polygon clipped to the
// horizon of the shaded point, in float; it shades the rect and polygon lights only (its registry
// row). GLSL twin: glsl/lighting/polygon_light_exact.glsl (same names). The double form is
// polygonIrradiance (scene/lights/polygon.h); the reference integrates over the clipped polygon's
// area (polygonIntegrate). tests/test_polygon_light_exact.cpp holds the three together.
//
// The lab's axes (core/conventions.h): the formula has no frame of its own; it needs the shaded
// point p, its unit normal n (any direction, not Arvo's z) and the vertices v_i relative to p, all
// in world coordinates. The irradiance of a polygon of exitance M = pi L is M times the form
// factor quoted below, so E = (L/2) sum.
// The sum is negative for vertices counter-clockwise seen from the lit side (the lab's rule):
// E = -(L/2) sum, the sign flipped where p sees a two-sided light's back.
#include <algorithm>
#include <cmath>

#include "lighting/brdf_under_lights.h"
#include "technique/rows.h"
#include "technique/technique.h"

namespace shadelab::twin::polygon_light_exact {

// Lambert 1760; Arvo 1995, "Applications of irradiance tensors to the simulation of non-Lambertian phenomena".
extern const char* const kFormula =
    "F = 1/(2 pi) sum_i acos(v_i.v_i+1) n.normalize(v_i x v_i+1), E = pi L F, v_i the unit vectors from p "
    "to the polygon's vertices clipped to the horizon n.v >= 0";

namespace {
// The `clip` choice (GLSL: CLIP_* of technique/choices.glsl).
enum class Clip { Exact, None };
}  // namespace

// An edge's term of the sum, theta n.(a x b)/|a x b| for the edge from a to b = a + e (relative
// to p), less (n x c).e / D, which sums to 0 over the closed polygon; in float without the
// cancellations that cost the plain form up to 1e-3 relative for a small or distant light:
// - the angle is atan2(|a x b|, a.b), not acos(a.b): acos is ill-conditioned at 1, where a small
//   or distant edge has its angle (and Mesa's acos is 2e-4 off there);
// - a x b is taken as a x e: for nearly parallel a and b, a x b cancels to rounding, a x e does not;
// - the sum: for a light of angular size theta its terms are O(theta) and E is O(theta^2), so the
//   plain sum loses a factor theta (relative error eps/(theta cos)). With a = c + r_a (c the
//   light's centre from p, r_a the vertex from the centre, each to float's precision) and
//   w = theta/|a x e|, the term is (w - 1/D) (n x c).e + w n.(r_a x e), D = c.c + R^2 (R the
//   light's radius): both parts O(theta^2), and w - 1/D = (D - q)/(q D) atan(t)/t + (atan(t)/t - 1)/D, q = a.b,
//   t = |a x e|/q, D - q = R^2 - c.(r_a + r_b) - r_a.r_b, formed without cancellation (atan(t)/t - 1
//   by its series) where t < 0.1; elsewhere (a large or near edge) the plain term.
// Zero for a zero-length edge (a vertex on the horizon gives one).
float exactEdge(glm::vec3 c, glm::vec3 ra, glm::vec3 rb, glm::vec3 e, glm::vec3 n, float R2) {
  const glm::vec3 a = c + ra;
  const glm::vec3 axe = glm::cross(a, e);
  const float s = glm::length(axe);
  if (!(s > 0.0f)) return 0.0f;
  const float D = glm::dot(c, c) + R2, q = glm::dot(a, c + rb), t = s / q;
  if (!(q > 0.0f && t < 0.1f)) return std::atan2(s, q) * (glm::dot(n, axe) / s) - glm::dot(glm::cross(n, c), e) / D;
  const float t2 = t * t;
  const float gm1 = t2 * (-1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (-1.0f / 7.0f + t2 * (1.0f / 9.0f))));  // atan(t)/t - 1
  const float dw = (1.0f + gm1) * ((R2 - glm::dot(c, ra + rb) - glm::dot(ra, rb)) / (q * D)) + gm1 / D;  // theta/s - 1/D
  return dw * glm::dot(glm::cross(n, c), e) + (dw + 1.0f / D) * glm::dot(n, glm::cross(ra, e));
}

// E / L at p with unit normal n from light L's polygon. Clip::Exact: the polygon clipped to the
// horizon n.(x - p) >= 0 on the fly (Sutherland & Hodgman 1974, one plane: each edge's part above,
// and the horizon segment from where the polygon leaves to where it comes back); Clip::None: the
// whole polygon, whose part below the horizon subtracts (clamped at 0). Vertices are carried
// relative to the light's centre (exactEdge).
float polygonLightExact(const Light& L, glm::vec3 p, glm::vec3 n, Clip clip) {
  const glm::vec3 c = L.position - p;
  const float side = -glm::dot(L.direction, c);
  const bool front = side > 0.0f;
  if (!front && !(L.twoSided && side < 0.0f)) return 0.0f;  // its back (or edge-on: no solid angle)
  const int count = int(L.vertices.size());
  if (count < 3) return 0.0f;
  const float R2 = L.radius * L.radius, hc = glm::dot(n, c);
  float sum = 0.0f;
  glm::vec3 exitAt(0.0f), entryAt(0.0f);
  bool exited = false, entered = false;
  glm::vec3 ra = L.vertices[0] - L.position;
  float ha = hc + glm::dot(n, ra);
  for (int k = 0; k < count; ++k) {
    const glm::vec3 rb = L.vertices[size_t(k + 1 == count ? 0 : k + 1)] - L.position, e = rb - ra;
    const float hb = hc + glm::dot(n, rb);
    if (clip != Clip::Exact || (ha >= 0.0f && hb >= 0.0f)) {
      sum += exactEdge(c, ra, rb, e, n, R2);
    } else if (ha >= 0.0f || hb >= 0.0f) {
      const float t = ha / (ha - hb);
      const glm::vec3 x = ra + e * t;
      if (ha >= 0.0f) {
        sum += exactEdge(c, ra, x, e * t, n, R2);
        exitAt = x;
        exited = true;
      } else {
        sum += exactEdge(c, x, rb, e * (1.0f - t), n, R2);
        if (exited) sum += exactEdge(c, exitAt, x, x - exitAt, n, R2);
        else entryAt = x;
        entered = !exited;
        exited = false;
      }
    }
    ra = rb, ha = hb;
  }
  if (entered && exited) sum += exactEdge(c, exitAt, entryAt, entryAt - exitAt, n, R2);
  return std::max((front ? -0.5f : 0.5f) * sum, 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const Clip clip = in.params.choiceAs<Clip>("clip", {{"exact", Clip::Exact}, {"none", Clip::None}});
  return [=](const Surface& s) {
    glm::vec3 sum(0.0f);
    for (const Light& L : lights) sum += L.emission * polygonLightExact(L, s.position, s.normal, clip);
    return sum;
  };
}

// Exact by another route: the irradiance integrated over each polygon's area above the horizon.
CpuShader reference(const ShadeInputs& in) { return lightIrradianceReference(in); }

namespace {
// Lambert's edge sum where the horizon leaves a sliver of a light: its O(1) terms cancel to a small
// E, so float rounding is a larger share of it there. p99 relative over the object measured 2.3e-4
// GL against twin (GL and twin each 2e-4 against the double form) on the sphere under the branch
// cases' area rig at 96x54, 9e-6 under the hard rig, RMS at most 5e-6; acos in place of atan2
// reads 5.9e-4 (tests/test_polygon_light_exact.cpp).
constexpr Tolerance kPolygonSliverTolerance{5e-4f, 1e-3f,
    "Lambert's edge sum cancels where the horizon leaves a sliver of a light (p99 measured 2.3e-4, GL and twin alike against double)",
    4e-4f};
const DomainCase kBelowHorizon{
    "below-horizon",
    "clip = none and part of the light below the horizon: the edge formula assumes the polygon above it, so that part "
    "subtracts (clamped at 0); the method's value, marked",
    false};

// In the light's plane (0, the limit), or with clip = none, a vertex below the horizon.
const DomainCase* domain(const ParamValues& p, const Light& L, const Surface& s) {
  if (lightPlace(L, s.position) == LightPlace::InPlane) return &kInLightPlane;
  if (p.choice("clip") != "none") return nullptr;
  for (const glm::vec3& v : L.vertices)
    if (glm::dot(s.normal, v - s.position) < 0.0f) return &kBelowHorizon;
  return nullptr;
}
}  // namespace

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "polygon-light-exact",
      .family = "lighting",
      .question = kSphereLightsQuestion,
      .summary = "Rect and polygon lights, exact: Lambert's edge formula over the polygon clipped to the horizon (Arvo 1995)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::choice("clip", {"exact", "none"}, 0,
                           "the polygon clipped to the horizon (exact), or whole: its part below the horizon subtracts "
                           "(too dark where a light straddles the horizon, clamped at 0)")
                     .sweeping({1})},
      .glsl = "lighting/polygon_light_exact.glsl",
      .cpu = cpuTwin,
      .tolerance = kPolygonSliverTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Rect, LightKind::Polygon}),
      .domain = domain};
}

}  // namespace shadelab::twin::polygon_light_exact
