// representative-point's tube branch (Karis 2013, "Tube lights"): a tube whose ends meet is the
// sphere light of its radius, bit for bit; a thin tube's diffuse against the reference's
// irradiance (and Karis's line form beside it); the GGX reference over a tube against the
// sphere's where its ends meet, and its own error; and the tube branch on osmesa and egl against
// the twin, its tolerance catching the tube branch broken three ways.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "branch_cases.h"
#include "core/conventions.h"
#include "core/diff.h"
#include "helpers.h"
#include "lighting/area_reference.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "scene/lights/sphere.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

const Technique& technique() { return findTechnique("representative-point"); }

Light tubeLight(glm::vec3 a, glm::vec3 b, float r, float radiance = 1.0f) {
  return test::rig_detail::tube(a, b, r, glm::vec3(radiance));
}
Light sphereLight(glm::vec3 c, float r, float radiance = 1.0f) {
  return Light{LightKind::Sphere, c, {0, 1, 0}, r, glm::vec3(radiance)};
}

glm::vec3 shadeTwin(const std::vector<Light>& lights, const ParamValues& p, glm::vec3 pos, glm::vec3 n, glm::vec3 v) {
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
  static const Precomputed pre = technique().prepare(env, p);  // reads no parameter (its precomputeReads)
  const ShadeInputs in{p, pre, env, lights};
  Surface s{};
  s.position = pos, s.normal = n, s.view = v;
  return technique().cpu(in)(s);
}

glm::dvec3 cosineOf(const glm::dvec3& w, const void* c) {
  return glm::dvec3(std::max(glm::dot(*static_cast<const glm::dvec3*>(c), w), 0.0));
}
double referenceIrradiance(const Light& L, glm::dvec3 p, glm::dvec3 n, int quality) {
  return lightKindSpec(LightKind::Tube).integrate(L, p, n, GaussLegendre(kReferenceOrder * quality), cosineOf, &n).x;
}

// Karis 2013's line irradiance (the integral of n.L/|L|^3 along the segment, per unit of its
// parameter) times the tube's width 2r and length, clamped at 0 as his notes do; the caps by
// Snyder (half a sphere at each end), as the twin adds them.
double karisLineForm(const Light& L, glm::dvec3 p, glm::dvec3 n) {
  const glm::dvec3 L0 = glm::dvec3(L.vertices[0]) - p, L1 = glm::dvec3(L.vertices[1]) - p;
  const double l0 = glm::length(L0), l1 = glm::length(L1), r = L.radius;
  const double line = std::max((glm::dot(n, L0) / l0 + glm::dot(n, L1) / l1) / (l0 * l1 + glm::dot(L0, L1)), 0.0);
  const double caps = 0.5 * sphereIrradianceExact(r * r / (l0 * l0), glm::dot(n, L0) / l0) +
                      0.5 * sphereIrradianceExact(r * r / (l1 * l1), glm::dot(n, L1) / l1);
  return caps + 2.0 * r * glm::length(L1 - L0) * line;
}

}  // namespace

TEST_CASE("representative point: a tube whose ends meet is the sphere light of its radius - every method - widening - renormalise (bit for bit)") {
  const Technique& t = technique();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const auto unit = [&] {
    for (;;) {
      const glm::vec3 w(u(rng), u(rng), u(rng));
      if (glm::dot(w, w) > 1e-2f && glm::dot(w, w) <= 1.0f) return glm::normalize(w);
    }
  };
  int compared = 0, differ = 0;
  for (const char* method : {"karis", "point"})
    for (const char* widening : {"1/3", "1/2"})
      for (bool renormalise : {true, false})
        for (float roughness : {0.05f, 0.3f, 1.0f}) {
          ParamValues p(t.params);
          p.set("method", t.param("method")->choiceIndex(method));
          p.set("widening", t.param("widening")->choiceIndex(widening));
          p.set("renormalise", renormalise);
          p.set("roughness", roughness);
          for (int i = 0; i < 200; ++i) {
            const glm::vec3 c = 2.0f * glm::vec3(u(rng), u(rng), u(rng)), n = unit();
            glm::vec3 v = unit();
            if (glm::dot(n, v) < 0.0f) v = -v;
            const float radius = 0.05f + 0.5f * (u(rng) + 1.0f);
            const glm::vec3 a = shadeTwin({tubeLight(c, c, radius, 3.0f)}, p, glm::vec3(0.0f), n, v);
            const glm::vec3 b = shadeTwin({sphereLight(c, radius, 3.0f)}, p, glm::vec3(0.0f), n, v);
            ++compared;
            if (a != b) {
              ++differ;
              const std::string m = method, w = widening;
              CAPTURE(m);
              CAPTURE(w);
              CAPTURE(roughness);
              FAIL_CHECK("tube " << a.x << " against sphere " << b.x);
            }
          }
        }
  MESSAGE(compared << " shadings compared, " << differ << " differ");
  CHECK(differ == 0);
}

TEST_CASE("representative point: a thin tube's diffuse against the reference's irradiance (4e-3) - Karis's line form beside it") {
  // The diffuse alone: the twin at albedo 1 less the twin at albedo 0, times pi / L.
  const Technique& t = technique();
  ParamValues lit(t.params), black(t.params);
  for (ParamValues* p : {&lit, &black}) p->set("ambient_radiance", glm::vec3(0.0f));
  lit.set("albedo", glm::vec3(1.0f));
  black.set("albedo", glm::vec3(0.0f));
  const glm::vec3 n(0, 1, 0), v = glm::normalize(glm::vec3(0.2f, 1.0f, 0.5f));
  struct Case {
    const char* name;
    Light L;
  } cases[] = {
      {"overhead, across", tubeLight({-0.5f, 1.0f, 0.0f}, {0.5f, 1.0f, 0.0f}, 0.01f)},
      {"tilted, to one side", tubeLight({0.3f, 0.4f, 0.2f}, {1.1f, 1.0f, 0.6f}, 0.01f)},
      {"along the normal", tubeLight({0.4f, 0.3f, 0.0f}, {0.4f, 1.5f, 0.0f}, 0.01f)},
      {"seen from beyond its end", tubeLight({0.3f, 0.5f, 0.0f}, {1.5f, 0.8f, 0.0f}, 0.01f)},
      {"straddling the horizon", tubeLight({0.4f, -0.4f, 0.5f}, {0.8f, 0.6f, 0.9f}, 0.01f)},
      {"thicker (r = len / 10), overhead", tubeLight({-0.5f, 1.0f, 0.0f}, {0.5f, 1.0f, 0.0f}, 0.1f)},
  };
  double worst = 0.0;
  for (const Case& c : cases) {
    const std::vector<Light> L{c.L};
    const double twin = (shadeTwin(L, lit, glm::vec3(0.0f), n, v) - shadeTwin(L, black, glm::vec3(0.0f), n, v)).x * conv::kPi;
    const double ref = referenceIrradiance(c.L, glm::dvec3(0.0), glm::dvec3(n), 1);
    const double own = std::abs(ref - referenceIrradiance(c.L, glm::dvec3(0.0), glm::dvec3(n), 4)) / ref;
    const double err = std::abs(twin - ref) / ref, karis = std::abs(karisLineForm(c.L, glm::dvec3(0.0), glm::dvec3(n)) - ref) / ref;
    MESSAGE(std::string(c.name) << ": E/L " << ref << " (own error " << own << "); the twin's thin cylinder " << err << ", Karis's line form "
                   << karis);
    CHECK(own < 1e-5);
    if (c.L.radius <= 0.01f) {
      worst = std::max(worst, err);
      CHECK_MESSAGE(err < 4e-3, std::string(c.name));  // O(r/d): 2.8e-3 measured at r/d = 1/50, 4e-4 at 1/500
    }
  }
  MESSAGE("thin tubes (r = 0.01): worst relative error of the twin's diffuse " << worst);
}

TEST_CASE("representative point: the GGX reference over a tube is the sphere's where its ends meet - and its own error") {
  const glm::dvec3 n(0, 1, 0), f0(0.9);
  const double t = 40.0 * conv::kPiD / 180.0;
  const glm::dvec3 v(-std::sin(t), std::cos(t), 0.0);
  for (double roughness : {0.05, 0.3, 1.0}) {
    // The mirror ray from v towards (sin 40, cos 40, 0): the ball on it, then off it.
    for (const glm::vec3 c : {glm::vec3(0.96f, 1.15f, 0.0f), glm::vec3(0.5f, 1.4f, 0.6f)}) {
      const double tube = ggxSpecularFromLight(tubeLight(c, c, 0.3f), glm::dvec3(0.0), n, v, f0, roughness, 1).x;
      const double sphere = ggxSpecularFromLight(sphereLight(c, 0.3f), glm::dvec3(0.0), n, v, f0, roughness, 1).x;
      CAPTURE(roughness);
      CHECK(std::abs(tube - sphere) / sphere < 1e-5);
    }
  }
  // A long tube across the mirror ray; one straddling the horizon on the mirror ray of a grazing
  // view (80 deg); and bench area-lights' plane seen 10 deg above it, its tube straddling (2.35 m
  // off, 20 deg out of level), at the point where the polar quadrature's steps crossed it
  // obliquely without a sample inside (1.6e-2 at r = 0.05 without its axis sampled): quality 1 against 4.
  const double g = 80.0 * conv::kPiD / 180.0, e = 10.0 * conv::kPiD / 180.0;
  const glm::dvec3 grazing(-std::sin(g), std::cos(g), 0.0), camera(0.0, 3.2 * std::sin(e), 3.2 * std::cos(e));
  const glm::dvec3 far(0.5833, 0.0, -1.9167);
  const struct {
    const char* name;
    Light L;
    glm::dvec3 p, v;
  } own[] = {{"across the mirror ray", tubeLight({0.5f, 1.2f, -0.8f}, {1.3f, 1.0f, 0.9f}, 0.06f), glm::dvec3(0.0), v},
             {"straddling the horizon", tubeLight({1.5f, -0.2f, -0.4f}, {1.5f, 0.4f, 0.4f}, 0.1f), glm::dvec3(0.0), grazing},
             {"thin and far, crossed obliquely", tubeLight({-0.5638f, -0.2052f, -2.35f}, {0.5638f, 0.2052f, -2.35f}, 0.08f), far,
              glm::normalize(camera - far)}};
  for (const auto& c : own)
    for (double roughness : {0.05, 0.4}) {
      const double q1 = ggxSpecularFromLight(c.L, c.p, n, c.v, f0, roughness, 1).x;
      const double q4 = ggxSpecularFromLight(c.L, c.p, n, c.v, f0, roughness, 4).x;
      MESSAGE(std::string(c.name) << " at r = " << roughness << ": specular " << q4 << ", own error " << std::abs(q1 - q4) / q4);
      CHECK(std::abs(q1 - q4) / q4 < 1e-4);
    }
}

TEST_CASE("pixel diff tolerance: representative-point's tube branch - GL against its twin on osmesa and egl - catches the tube branch broken") {
  // The branch tests' case tube and the hard rig's tubes on the plane and the sphere (96x54),
  // Karis at its defaults: GL within the technique's tolerance (kTerminatorTolerance: measured
  // here rel RMSE 1.8e-5, p99 4.1e-5, against 5e-4 and 6e-4); each slip of the tube branch out of it.
  const Technique& t = technique();
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.02f)), 0, 0, "dim");
  std::vector<Light> tubes{test::caseTube()};
  for (const Light& L : test::hardLightRig())
    if (L.kind == LightKind::Tube) tubes.push_back(L);
  const auto jobOn = [&](ObjectKind k) {
    RenderJob j;
    j.technique = &t;
    j.params = ParamValues(t.params);
    j.camera = k == ObjectKind::Plane ? Camera{{0, 0.6f, 3.2f}, {0, -0.6f, 0}, 50} : Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45};
    j.object.kind = k;
    j.object.center = k == ObjectKind::Plane ? glm::vec3(0, -1, 0) : glm::vec3(0);
    j.object.radius = k == ObjectKind::Plane ? 2.0f : 1.0f;
    j.width = 96, j.height = 54;
    j.env = &env;
    j.lights = tubes;
    return j;
  };
  struct Slip {
    const char *from, *to, *mistake;
  };
  const Slip slips[] = {
      {"clamp((dot(r, L0) * rd - dot(L0, Ld)) / den, 0.0, 1.0)", "(dot(r, L0) * rd - dot(L0, Ld)) / den", "the segment parameter not clamped"},
      {"(alpha / wide) * (alpha / wide) * (wide / line)", "(alpha / wide) * (alpha / wide)", "the line's normalisation dropped"},
      {"s0 = max(s0, -a / b);", "s0 = s0;", "the body not clipped to the horizon where it rises"},
  };
  for (const std::string backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    CAPTURE(backend);
    const std::string original = gl.loader().readFile(t.glsl);
    std::vector<int> caught(std::size(slips), 0);  // on the plane or the sphere (the plane's horizon cuts no tube)
    for (ObjectKind k : {ObjectKind::Plane, ObjectKind::Sphere}) {
      const RenderJob job = jobOn(k);
      const std::string object = objectKindName(k);
      CAPTURE(object);
      const Precomputed pre = precomputeFor(job);
      const Image cpu = renderCpu(job, pre);
      const PixelMask mask = surfaceMask(job);
      gl.loader().clearOverrides();
      gl.clearPrograms();
      const DiffStats ok = diffImages(gl.render(job, pre), cpu, {.mask = &mask});
      MESSAGE(backend << " " << object << ": rel RMSE " << ok.relRmse << ", outliers " << ok.outlierFraction << ", p99 " << ok.p99Rel);
      CHECK(t.tolerance.accepts(ok).accepted());
      for (size_t i = 0; i < std::size(slips); ++i) {
        std::string text = original;
        const size_t at = text.find(slips[i].from);
        REQUIRE_MESSAGE(at != std::string::npos, "mutation target not found in " << t.glsl << ": " << slips[i].from);
        text.replace(at, std::string(slips[i].from).size(), slips[i].to);
        gl.loader().setOverride(t.glsl, text);
        gl.clearPrograms();
        const DiffStats d = diffImages(gl.render(job, pre), cpu, {.mask = &mask});
        MESSAGE("  " << std::string(slips[i].mistake) << ": rel RMSE " << d.relRmse << ", p99 " << d.p99Rel);
        if (!t.tolerance.accepts(d).accepted()) ++caught[i];
      }
    }
    gl.loader().clearOverrides();
    for (size_t i = 0; i < std::size(slips); ++i) CHECK_MESSAGE(caught[i] > 0, std::string(slips[i].mistake) << " passed on " << backend);
  }
}

