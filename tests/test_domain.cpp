// Methods outside their domain (technique.h: DomainCase): the shading point inside a sphere or
// tube light, a planar light in the shading point's plane, a point light at it, a light below the
// horizon. Each returns its defined limit where it is defined (the physical value, which the
// reference gives too), or is named as outside.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "branch_cases.h"
#include "brdf/ggx_microfacet.h"
#include "brdf/ltc_table.h"
#include "core/conventions.h"
#include "core/diff.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

// Inside the light the twin reads GGX's directional albedo from a 32^2 float DFG table, bilinear
// (the diffuse rho L is exact): measured 5.5e-4 of the whole at worst over the cases below.
constexpr double kDfgTableTolerance = 2e-3;
// The reference over a light on every side: its polar quadrature over the hemisphere; measured
// 7.6e-8 against the closed form.
constexpr double kReferenceTolerance = 1e-5;

struct Shade {
  const Technique& t;
  ParamValues p;
  explicit Shade(const char* name) : t(findTechnique(name)), p(t.params) {}
  Shade& set(const std::string& key, ParamValue v) {
    p.set(key, std::move(v));
    return *this;
  }
  Shade& choose(const std::string& key, const char* value) { return set(key, t.param(key)->choiceIndex(value)); }
  glm::vec3 at(const std::vector<Light>& lights, glm::vec3 n, glm::vec3 v, bool reference = false) const {
    const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
    const Precomputed pre = t.prepare(env, p);
    const std::vector<Light> shaded = t.lights.filter(lights);
    Surface s{};
    s.position = glm::vec3(0.0f), s.normal = n, s.view = v;
    return (reference ? t.reference : t.cpu)(ShadeInputs{p, pre, env, shaded})(s);
  }
};

Light sphere(glm::vec3 c, float r, float radiance) { return Light{LightKind::Sphere, c, {0, 1, 0}, r, glm::vec3(radiance)}; }
Light tube(glm::vec3 a, glm::vec3 b, float r, float radiance) { return test::rig_detail::tube(a, b, r, glm::vec3(radiance)); }

// L (rho + F0 A + B) + the ambient: Lambert and GGX under radiance L from every direction above
// the horizon, (A, B) the split sum's DFG by its own quadrature (brdf/ggx_microfacet.h), at 96 nodes.
double physicalInside(const Shade& s, double L, double nv) {
  const double alpha = std::max(double(s.p.real("roughness")) * s.p.real("roughness"), ltc::kMinAlpha);
  const glm::dvec2 ab = ggx::splitSumDfg(nv, alpha, 96);
  return L * (s.p.vec("albedo").x + s.p.vec("f0").x * ab.x + ab.y) + s.p.vec("ambient_reflectance").x * s.p.vec("ambient_radiance").x;
}

}  // namespace

TEST_CASE("domain: representative-point inside a tube or sphere light gives the light on every side - every method - and so does its reference") {
  // The tube (ends at y = 2, radiance 5) at radius 3, 100 and 1000: 4.69, 71.3 and 689.9
  // before, growing with the radius (its thin-cylinder body, linear in R); a sphere about the
  // same point, and one whose centre lies below the horizon (Karis's point behind p: no specular).
  const glm::vec3 n(0, 1, 0);
  const struct {
    const char* name;
    Light L;
  } cases[] = {{"tube, radius 3", tube({-1, 2, 0}, {1, 2, 0}, 3.0f, 5.0f)},
               {"tube, radius 100", tube({-1, 2, 0}, {1, 2, 0}, 100.0f, 5.0f)},
               {"tube, radius 1000", tube({-1, 2, 0}, {1, 2, 0}, 1000.0f, 5.0f)},
               {"tube, p beside its end cap", tube({0.5f, 0.2f, 0}, {3, 0.2f, 0}, 0.6f, 5.0f)},
               {"sphere, centre above", sphere({0, 2, 0}, 1000.0f, 5.0f)},
               {"sphere, centre below", sphere({0, -2, 0}, 3.0f, 5.0f)}};
  double worst = 0.0, worstReference = 0.0;
  for (const char* method : {"karis", "point"})
    for (float roughness : {0.05f, 0.3f, 1.0f})
      for (float theta : {0.0f, 60.0f}) {
        Shade s("representative-point");
        s.choose("method", method).set("roughness", roughness);
        const float t = theta * conv::kPi / 180.0f;
        const glm::vec3 v(std::sin(t), std::cos(t), 0.0f);
        for (const auto& c : cases) {
          const double want = physicalInside(s, 5.0, std::cos(double(t)));
          const double twin = s.at({c.L}, n, v).x, err = std::abs(twin - want) / want;
          worst = std::max(worst, err);
          CAPTURE(c.name);
          CAPTURE(method);
          CAPTURE(roughness);
          CAPTURE(theta);
          CHECK_MESSAGE(err < kDfgTableTolerance, "twin " << twin << " against " << want);
          if (std::string(method) == "karis" && theta > 0.0f) {  // the reference's cost: one view a roughness
            const double ref = s.at({c.L}, n, v, true).x;
            worstReference = std::max(worstReference, std::abs(ref - want) / want);
            CHECK_MESSAGE(std::abs(ref - want) / want < kReferenceTolerance, "reference " << ref << " against " << want);
          }
        }
      }
  MESSAGE("inside a light: against L (rho + F0 A + B), worst relative: the twin " << worst << ", the reference " << worstReference);
  // domain = method: the method's own value there, out of its domain (the 689.9).
  Shade method("representative-point");
  method.choose("domain", "method");
  const double before = method.at({cases[2].L}, n, n).x;
  MESSAGE("domain = method, the tube of radius 1000: " << before);
  CHECK(before > 600.0);
}

TEST_CASE("domain: a light thick enough to reach past the thin cylinder's bound gives at most pi L of diffuse") {
  // A point 0.05 outside a tube of radius 1 (its axis 1.05 above, 2 m long): the thin cylinder's
  // body alone is about (R/h) pi; the caps add to it. The light fills at most the hemisphere.
  Shade s("representative-point");
  s.set("f0", glm::vec3(0.0f)).set("albedo", glm::vec3(1.0f)).set("ambient_radiance", glm::vec3(0.0f));
  const glm::vec3 n(0, 1, 0);
  const double twin = s.at({tube({-1, 1.05f, 0}, {1, 1.05f, 0}, 1.0f, 1.0f)}, n, n).x;
  const double ref = s.at({tube({-1, 1.05f, 0}, {1, 1.05f, 0}, 1.0f, 1.0f)}, n, n, true).x;
  MESSAGE("E / (pi L) just outside a thick tube: twin " << twin << ", reference " << ref);
  CHECK(twin <= 1.0 + 1e-6);  // rho L with rho = 1: E = pi L at most
  CHECK(ref <= 1.0 + 1e-6);
}

TEST_CASE("domain: a two-sided rect or polygon lying in the shading plane gives 0 from ltc - polygon-light-exact and the reference") {
  // The shading point on a two-sided rect in its own plane (ltc gave 2.71 there facing up: its
  // polygon, all on the horizon, taken as above it, its back's winding reversed), beside it, and a rect and a
  // pentagon in a plane through p across its normal (edge-on, the normal in their plane).
  const glm::vec3 n(0, 1, 0), v = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
  using test::rig_detail::rect, test::rig_detail::polygon, test::rig_detail::regular;
  const struct {
    const char* name;
    Light L;
  } cases[] = {{"under p, two-sided, facing up", rect({0.3f, 0, 0.2f}, {0, 0, 1}, {1, 0, 0}, glm::vec3(5.0f), true)},
               {"under p, two-sided, facing down", rect({0.3f, 0, 0.2f}, {1, 0, 0}, {0, 0, 1}, glm::vec3(5.0f), true)},
               {"under p, one-sided", rect({0.3f, 0, 0.2f}, {1, 0, 0}, {0, 0, 1}, glm::vec3(5.0f))},
               {"beside p, two-sided", rect({3, 0, 0}, {1, 0, 0}, {0, 0, 1}, glm::vec3(5.0f), true)},
               {"across p's plane, two-sided", rect({0, 0.5f, 0.5f}, {0, 0.5f, 0}, {0, 0, 0.5f}, glm::vec3(5.0f), true)},
               {"pentagon across, two-sided", polygon(regular({0, 0.6f, 0.4f}, {0, 0, 1}, {0, 1, 0}, 0.5f, 5), glm::vec3(5.0f), true)}};
  for (const auto& c : cases) {
    CAPTURE(c.name);
    Shade ltc("ltc");
    ltc.set("ambient_radiance", glm::vec3(0.0f));
    for (const char* horizon : {"clip", "sphere-table", "sphere-analytic"}) {
      ltc.choose("horizon", horizon);
      CAPTURE(horizon);
      CHECK(ltc.at({c.L}, n, v).x == 0.0f);
    }
    CHECK(ltc.at({c.L}, n, v, true).x == 0.0f);
    Shade exact("polygon-light-exact");
    CHECK(exact.at({c.L}, n, v).x == 0.0f);
    CHECK(exact.at({c.L}, n, v, true).x == 0.0f);
  }
  // Beside the plane, both are lit again (the cases are not 0 by accident).
  const Light lifted = rect({0.3f, 0.01f, 0.2f}, {0, 0, 1}, {1, 0, 0}, glm::vec3(5.0f), true);
  CHECK(Shade("ltc").at({lifted}, n, v).x > 1.0f);
  CHECK(Shade("polygon-light-exact").at({lifted}, n, v).x > 1.0f);
}

TEST_CASE("domain: each case is named - inside-light - in-light-plane - at-point-light - below-horizon - and none within the domain") {
  const auto caseOf = [](const char* technique, const Light& L, glm::vec3 n, const char* param = nullptr, const char* value = nullptr) {
    const Technique& t = findTechnique(technique);
    ParamValues p(t.params);
    if (param) p.set(param, t.param(param)->choiceIndex(value));
    Surface s{};
    s.position = glm::vec3(0.0f), s.normal = n, s.view = n;
    const std::vector<Light> lights{exampleLight(LightKind::Point), L};  // the first apart: hits name the index
    const std::vector<DomainHit> hits = domainHits(t, p, lights, s);
    if (hits.empty()) return std::string("within");
    CHECK(hits.size() == 1);
    CHECK(hits[0].light == 1);
    return std::string(hits[0].domainCase->id) + (hits[0].domainCase->limit ? " (limit)" : " (method)");
  };
  const glm::vec3 up(0, 1, 0);
  const Light inTube = tube({-1, 2, 0}, {1, 2, 0}, 1000.0f, 5.0f), inSphere = sphere({0, 2, 0}, 3.0f, 5.0f);
  const Light apart = sphere({0, 2, 0}, 1.0f, 5.0f);
  const Light plane = test::rig_detail::rect({0.3f, 0, 0.2f}, {1, 0, 0}, {0, 0, 1}, glm::vec3(5.0f), true);
  const Light straddling = test::rig_detail::rect({0, 0, -2}, {1, 0, 0}, {0, 1, 0}, glm::vec3(5.0f));
  const Light below = sphere({0, -3, 0}, 1.0f, 5.0f);
  Light point = exampleLight(LightKind::Point);
  point.position = glm::vec3(0.0f);
  CHECK(caseOf("representative-point", inTube, up) == "inside-light (limit)");
  CHECK(caseOf("representative-point", inSphere, up) == "inside-light (limit)");
  CHECK(caseOf("representative-point", apart, up) == "within");
  CHECK(caseOf("lambert", inTube, up) == "inside-light (method)");
  CHECK(caseOf("ggx", inSphere, up) == "inside-light (method)");
  CHECK(caseOf("lambert", point, up) == "at-point-light (method)");
  CHECK(caseOf("lambert", apart, up) == "within");
  CHECK(caseOf("ltc", plane, up) == "in-light-plane (limit)");
  CHECK(caseOf("polygon-light-exact", plane, up) == "in-light-plane (limit)");
  CHECK(caseOf("polygon-light-exact", straddling, up) == "within");
  CHECK(caseOf("polygon-light-exact", straddling, up, "clip", "none") == "below-horizon (method)");
  CHECK(caseOf("light-vector", below, up) == "below-horizon (method)");
  CHECK(caseOf("light-vector", apart, up) == "within");
  CHECK(caseOf("sphere-light-exact", inSphere, up) == "within");  // Snyder's form holds there: pi L
}

TEST_CASE("domain: representative-point's limit inside a light - GL against its twin - catches the limit broken") {
  // The floor (y = -1) inside a sunk tube and a sunk sphere, seen from above: the pixels inside
  // take the limit on both paths, within the technique's tolerance; each slip of it out of it.
  const Technique& t = findTechnique("representative-point");
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.02f)), 0, 0, "dim");
  RenderJob job;
  job.technique = &t;
  job.params = ParamValues(t.params);
  job.camera = Camera{{0, 1.2f, 2.8f}, {0, -1, 0}, 50};
  job.object.kind = ObjectKind::Plane;
  job.object.center = glm::vec3(0, -1, 0);
  job.object.radius = 2.0f;
  job.width = 96, job.height = 54;
  job.env = &env;
  job.lights = {tube({-1.0f, -0.9f, -0.3f}, {1.0f, -0.9f, -0.3f}, 0.4f, 2.0f), sphere({0.8f, -1.1f, 0.8f}, 0.5f, 3.0f)};
  const Precomputed pre = precomputeFor(job);
  const Image cpu = renderCpu(job, pre);
  const PixelMask mask = surfaceMask(job);
  size_t inside = 0;
  for (const DomainCount& c : domainCounts(job, mask)) inside += c.pixels;
  MESSAGE(inside << " of " << mask.count() << " surface pixels inside a light");
  REQUIRE(inside > mask.count() / 10);
  const struct {
    const char *from, *to, *mistake;
  } slips[] = {{"u_f0 * ab.x + ab.y", "u_f0 * ab.y + ab.x", "the DFG's A and B swapped"},
               {"u_domain == DOMAIN_LIMIT && insideCapsule(L0, Ld, L.radius)", "u_domain == DOMAIN_LIMIT && insideCapsule(L0, Ld, 0.8 * L.radius)",
                "the inside test on a smaller capsule"}};
  GlRenderer gl("osmesa");
  const std::string original = gl.loader().readFile(t.glsl);
  const DiffStats ok = diffImages(gl.render(job, pre), cpu, {.mask = &mask});
  MESSAGE("osmesa: rel RMSE " << ok.relRmse << ", p99 " << ok.p99Rel);
  CHECK(t.tolerance.accepts(ok).accepted());
  for (const auto& slip : slips) {
    std::string text = original;
    const size_t at = text.find(slip.from);
    REQUIRE_MESSAGE(at != std::string::npos, "mutation target not found in " << t.glsl << ": " << slip.from);
    gl.loader().setOverride(t.glsl, text.replace(at, std::string(slip.from).size(), slip.to));
    gl.clearPrograms();
    const DiffStats d = diffImages(gl.render(job, pre), cpu, {.mask = &mask});
    MESSAGE("  " << std::string(slip.mistake) << ": rel RMSE " << d.relRmse << ", p99 " << d.p99Rel);
    CHECK_MESSAGE(!t.tolerance.accepts(d).accepted(), std::string(slip.mistake));
  }
  gl.loader().clearOverrides();
}
