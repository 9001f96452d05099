// The light kinds (src/scene/light_kinds.h): each kind's description is complete and its GLSL
// defines what the dispatch calls; every kind reaches the config, the TOML the app saves, both
// render paths and the reference through its description alone; its exact irradiance, where it
// has one, is its reference's; the app's edits keep it valid. A kind added later is checked here
// without an edit.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "classroom/lights_edit.h"
#include "config/config.h"
#include "frame_check.h"
#include "helpers.h"
#include "render/cpu_renderer.h"
#include "render/gl_renderer.h"
#include "scene/lights/polar.h"
#include "technique/registry.h"
#include "core/conventions.h"
#include "core/paths.h"

using namespace shadelab;

namespace {
std::string glslText(const LightKindSpec& k) {
  std::ifstream in(shadelab::dataDir() + "/glsl/" + k.glsl);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool same(const Light& a, const Light& b, float tol) {
  auto close = [&](glm::vec3 x, glm::vec3 y) { return glm::length(x - y) <= tol * (1.0f + glm::length(y)); };
  if (a.kind != b.kind || a.twoSided != b.twoSided || a.vertices.size() != b.vertices.size()) return false;
  for (size_t i = 0; i < a.vertices.size(); ++i)
    if (!close(a.vertices[i], b.vertices[i])) return false;
  for (int i = 0; i < kLightOwnFloats; ++i)
    if (std::abs(a.own[size_t(i)] - b.own[size_t(i)]) > tol * (1 + std::abs(b.own[size_t(i)]))) return false;
  return close(a.position, b.position) && close(a.direction, b.direction) && close(a.emission, b.emission) &&
         std::abs(a.radius - b.radius) <= tol * (1 + b.radius);
}

// Every kind's example, lighting a sphere at the origin from its own place (the examples sit
// above and beside it), in scenes of at most kMaxLights each: a scene holds no more, and the
// kinds may outnumber it.
std::vector<std::vector<Light>> exampleScenes() {
  std::vector<std::vector<Light>> out;
  for (const LightKindSpec* k : lightKinds()) {
    if (out.empty() || out.back().size() == size_t(kMaxLights)) out.emplace_back();
    out.back().push_back(exampleLight(k->kind));
  }
  return out;
}
}  // namespace

TEST_CASE("light kinds: every description is complete - its GLSL defines what the dispatch calls") {
  REQUIRE(!lightKinds().empty());
  for (size_t i = 0; i < lightKinds().size(); ++i) {
    const LightKindSpec& k = *lightKinds()[i];
    CAPTURE(std::string(k.name));
    CHECK(int(k.kind) == int(i));  // its GLSL constant LIGHT_<NAME> is its index
    CHECK(&lightKindSpec(k.kind) == &k);
    CHECK(parseLightKind(k.name) == k.kind);
    CHECK(std::string(k.summary).size() > 10);
    CHECK(k.strength.key != nullptr);
    CHECK(bool(k.centreIrradiance));
    CHECK(bool(k.integrate));
    for (const LightParam& p : k.params) {
      CAPTURE(std::string(p.name));
      CHECK(std::string(p.help).size() > 3);
      // Each parameter sets one Light field of its type, or floats of the kind's own state.
      const bool vec = p.type == LightParam::Type::Point || p.type == LightParam::Type::Vector ||
                       p.type == LightParam::Type::Direction;
      CHECK(p.floatCount() == (vec ? 3 : p.type == LightParam::Type::Length || p.type == LightParam::Type::Angle ? 1 : 0));
      if (p.own >= 0) {
        CHECK(p.floatCount() > 0);
        CHECK(p.vecField == nullptr);
        CHECK(p.realField == nullptr);
      } else {
        CHECK((p.vecField != nullptr) == vec);
        CHECK((p.realField != nullptr) == (p.type == LightParam::Type::Length));
      }
      CHECK((p.flagField != nullptr) == (p.type == LightParam::Type::Flag));
      CHECK(&lightParam(k.kind, p.name) == &p);
    }
    // Its own parameters' floats lie in Light::own, none over another.
    std::vector<int> owner(kLightOwnFloats, -1);
    for (size_t i = 0; i < k.params.size(); ++i)
      for (int f = 0; f < (k.params[i].own >= 0 ? k.params[i].floatCount() : 0); ++f) {
        const int at = k.params[i].own + f;
        REQUIRE_MESSAGE((at >= 0 && at < kLightOwnFloats), k.params[i].name << " lies past Light::own");
        CHECK_MESSAGE(owner[size_t(at)] == -1, k.params[i].name << " overlaps another parameter in Light::own");
        owner[size_t(at)] = int(i);
      }
    CHECK(checkLight(exampleLight(k.kind)) == "");
    const std::string text = glslText(k);
    REQUIRE_MESSAGE(!text.empty(), "glsl/" << k.glsl << " is missing");
    CHECK(text.find(std::string("vec3 ") + k.glslPrefix + "CentreIrradiance(Light L") != std::string::npos);
    CHECK((text.find(std::string("bool ") + k.glslPrefix + "Intersect(Light L") != std::string::npos) == (k.intersect != nullptr));
  }
  CHECK(test::errorOf([] { parseLightKind("lantern"); }).find("known: " + lightKindNames()) != std::string::npos);
}

TEST_CASE("light kinds: each example survives the app's save and the config's read - unknown keys named") {
  const std::string dir = test::tmpDir("light-kinds");
  const std::string head = "[environment]\nfile = \"" + test::mediaPath("world/city.exr") + "\"\n[technique]\nname = \"lambert\"\n";
  for (const std::vector<Light>& lights : exampleScenes()) {
    const std::string path = test::writeFile(dir + "/c.toml", head);
    classroom::saveLightsToConfig(path, lights);
    const LabConfig c = loadConfig(path, {}, registryCatalog());
    REQUIRE(c.lights.size() == lights.size());
    for (size_t i = 0; i < lights.size(); ++i) {
      CAPTURE(lightKindName(lights[i].kind));
      CHECK(same(c.lights[i], lights[i], 1e-5f));
    }
  }
  for (const LightKindSpec* k : lightKinds()) {
    CAPTURE(std::string(k->name));
    // A key another kind has is not this kind's: named, with the keys it takes.
    const std::string body = head + classroom::lightsToml({exampleLight(k->kind)}) + "shininess = 3\n";
    const std::string e = test::errorOf([&] { loadConfig(test::writeFile(dir + "/k.toml", body), {}, registryCatalog()); });
    CHECK(e.find("unknown key 'lights[0].shininess'") != std::string::npos);
    for (const LightParam& p : k->params) CHECK(e.find(p.name) != std::string::npos);
  }
}

TEST_CASE("light kinds: GL and the CPU twin shade and draw every kind alike") {
  // Lambert under one light of each kind, drawn: the centre forms and the drawn shapes.
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  const Technique& t = findTechnique("lambert");
  for (const std::vector<Light>& lights : exampleScenes()) {
    RenderJob job = test::defaultsJob(t, env, Camera{{0, 1.2f, 4.5f}, {0, 0.6f, 0}, 55}, 192, 108);
    job.lights = lights;
    job.drawLights = true;
    test::checkGlAgainstTwin(job, t.tolerance);
    // Every drawn kind shows up: its light's radiance is somewhere in the CPU frame.
    const Image img = renderCpu(job, {});
    for (const Light& L : job.lights) {
      if (!lightKindSpec(L.kind).intersect) continue;
      CAPTURE(lightKindName(L.kind));
      bool seen = false;
      for (const glm::vec3& px : img.pixels) seen = seen || glm::length(px - L.emission) < 1e-4f;
      CHECK(seen);
    }
  }
}

TEST_CASE("light kinds: the exact irradiance equals the reference integration where a kind has one") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const GaussLegendre fine(48);
  for (const LightKindSpec* k : lightKinds()) {
    if (!k->exactIrradiance) continue;
    CAPTURE(std::string(k->name));
    const Light L = exampleLight(k->kind);
    double worst = 0.0;
    int lit = 0;
    for (int i = 0; i < 200; ++i) {
      // Points about the light's centre, normals all round: straddling, behind, facing.
      const glm::dvec3 p = glm::dvec3(L.position) + glm::dvec3(u(rng), u(rng) - 1.5, u(rng)) * 1.5;
      glm::dvec3 n(u(rng), u(rng), u(rng));
      if (glm::length(n) < 0.1) continue;
      n = glm::normalize(n);
      const double exact = k->exactIrradiance(L, p, n), ref = k->integrate(L, p, n, fine, clampedCosine, &n).x;
      if (exact > 1e-6) ++lit;
      worst = std::max(worst, std::abs(exact - ref) / std::max(exact, 1e-3));
    }
    MESSAGE(std::string(k->name) << ": exact against the reference, worst relative " << worst << " over " << lit << " lit points");
    CHECK(lit > 40);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("light kinds: move - turn and resize keep every example valid and move its centre as asked") {
  for (const LightKindSpec* k : lightKinds()) {
    CAPTURE(std::string(k->name));
    Light L = exampleLight(k->kind);
    const glm::vec3 c = L.position;
    moveLight(L, {0.5f, -0.25f, 1.0f});
    CHECK(checkLight(L) == "");
    const bool hasPlace = std::any_of(k->params.begin(), k->params.end(), [](const LightParam& p) {
      return p.type == LightParam::Type::Point || p.type == LightParam::Type::Points;
    });
    if (hasPlace) CHECK(glm::length(L.position - (c + glm::vec3(0.5f, -0.25f, 1.0f))) < 1e-5f);
    rotateLight(L, glm::mat3(glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)));  // 90 deg about +Y
    CHECK(checkLight(L) == "");
    if (hasPlace) CHECK(glm::length(L.position - (c + glm::vec3(0.5f, -0.25f, 1.0f))) < 1e-5f);
    scaleLight(L, 1.5f);
    CHECK(checkLight(L) == "");
  }
}

namespace {
// A light of kind k placed at random about the origin, a point p and a great circle (r, e) through
// r, for the arc tests.
struct ArcCase {
  Light light;
  glm::dvec3 p, r, e;
};
ArcCase randomArcCase(const LightKindSpec& k, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ArcCase c{k.example, {}, {}, {}};
  c.light.position = glm::vec3(float(u(rng)), float(u(rng)), float(u(rng))) * 2.0f;
  c.light.radius = float(0.05 + 0.5 * (u(rng) + 1.0));
  c.light.direction = glm::normalize(glm::vec3(float(u(rng)), float(u(rng)), float(u(rng))));
  deriveLight(c.light);
  c.p = glm::dvec3(u(rng), u(rng), u(rng));
  c.r = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
  c.e = glm::normalize(glm::cross(c.r, glm::dvec3(u(rng), u(rng), u(rng))));
  return c;
}
}  // namespace

TEST_CASE("light kinds: a closed-form arc is the interval the drawn shape is seen in along the great circle") {
  // Against the drawn shape sampled at 20001 points of rho in [0, pi]: the arc's ends within two
  // samples, and nothing seen outside it.
  std::mt19937 rng(7);
  const int samples = 20001;
  for (const LightKindSpec* k : lightKinds()) {
    if (!k->arc) continue;
    int cases = 0;
    for (int trial = 0; trial < 1000; ++trial) {
      const ArcCase c = randomArcCase(*k, rng);
      const Light& L = c.light;
      const glm::dvec3 p = c.p, r = c.r, e = c.e;
      double a0 = 0, a1 = 0;
      const bool any = k->arc(L, p, r, e, a0, a1);
      double lo = 1e9, hi = -1e9;
      for (int i = 0; i < samples; ++i) {
        const double rho = conv::kPiD * i / (samples - 1);
        const glm::dvec3 w = std::cos(rho) * r + std::sin(rho) * e;
        float t;
        glm::vec3 radiance;
        if (k->intersect(L, glm::vec3(p), glm::vec3(w), t, radiance) && radiance.x > 0.0f) lo = std::min(lo, rho), hi = std::max(hi, rho);
      }
      const double step = conv::kPiD / (samples - 1);
      INFO(std::string(k->name) << " trial " << trial << ": arc " << any << " [" << a0 << ", " << a1 << "], drawn [" << lo << ", " << hi << "]");
      if (lo > hi) {
        CHECK((!any || a1 - a0 < 2 * step));
        continue;
      }
      ++cases;
      REQUIRE(any);
      CHECK(std::abs(a0 - lo) <= 2 * step);
      CHECK(std::abs(a1 - hi) <= 2 * step);
    }
    CHECK(cases > 30);  // the draw saw the light often enough to mean something
  }
}

TEST_CASE("light kinds: an arc in half tangents is the arc's interval as tan(rho / 2) - inside - outside - empty") {
  // Named tolerance kHalfTanTolerance: the two round differently (angles by arc tangents, or
  // quotients of the ends' coordinates): compared as angles, 2 atan(t) against rho, 1e-12 rad.
  constexpr double kHalfTanTolerance = 1e-12;
  std::mt19937 rng(11);
  int kinds = 0;
  for (const LightKindSpec* k : lightKinds()) {
    if (!k->arcHalfTan) continue;
    REQUIRE(bool(k->arc));
    ++kinds;
    int found = 0, empty = 0, inside = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const ArcCase c = randomArcCase(*k, rng);
      const Light& L = c.light;
      const glm::dvec3 p = c.p, r = c.r, e = c.e;
      double a0 = 0, a1 = 0, t0 = 0, t1 = 0;
      const bool any = k->arc(L, p, r, e, a0, a1), anyT = k->arcHalfTan(L, p, r, e, t0, t1);
      INFO(std::string(k->name) << " trial " << trial << ": arc " << any << " [" << a0 << ", " << a1 << "], half tangents "
                                << anyT << " [" << t0 << ", " << t1 << "]");
      REQUIRE(any == anyT);
      if (!any) {
        ++empty;
        continue;
      }
      (a0 == 0.0 && a1 == conv::kPiD ? inside : found) += 1;
      const auto near = [&](double t, double a) { return std::abs(2.0 * std::atan(t) - a) <= kHalfTanTolerance; };
      CHECK(near(t0, a0));
      CHECK(near(t1, a1));
    }
    CHECK(found > 1000);
    CHECK(empty > 1000);
    CHECK(inside > 10);
  }
  CHECK(kinds >= 1);  // the tube's
}

namespace {
// The irradiance's integrand, counting its calls: a reference that returns at once makes none.
struct CountedCosine {
  glm::dvec3 n;
  mutable long calls = 0;
};
glm::dvec3 countedCosine(const glm::dvec3& w, const void* ctx) {
  const auto* c = static_cast<const CountedCosine*>(ctx);
  ++c->calls;
  return glm::dvec3(std::max(glm::dot(c->n, w), 0.0));
}

// The lights of no size the config accepts: each kind of radius 0 (a tube's ends apart and met).
std::vector<std::pair<std::string, Light>> noSizeLights() {
  std::vector<std::pair<std::string, Light>> out;
  for (LightKind k : {LightKind::Sphere, LightKind::Disc, LightKind::Tube}) {
    Light L = exampleLight(k);
    L.radius = 0.0f;
    out.push_back({std::string(lightKindName(k)) + " of radius 0", L});
  }
  Light point = exampleLight(LightKind::Tube);
  point.vertices = {point.vertices[0], point.vertices[0]};
  point.radius = 0.0f;
  deriveLight(point);
  out.push_back({"tube of radius 0 with equal ends", point});
  return out;
}
}  // namespace

TEST_CASE("light kinds: a light of no size gives no light - every reference returns at once - no technique shades it") {
  for (const LightKindSpec* k : lightKinds()) CHECK_MESSAGE(!lightHasNoSize(exampleLight(k->kind)), k->name);
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  for (const auto& [what, L] : noSizeLights()) {
    CAPTURE(what);
    CHECK(checkLight(L) == "");  // accepted: radius 0 is in range
    CHECK(lightHasNoSize(L));
    // The kind's reference and the polar quadrature (the GGX references') are 0 without a node:
    // seen from outside, beside, below, and from the light's own centre.
    for (const glm::dvec3 p : {glm::dvec3(0.0), glm::dvec3(L.position) + glm::dvec3(0.3, -0.2, 0.1), glm::dvec3(L.position)})
      for (const glm::dvec3 n : {glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0)}) {
        const CountedCosine c{n};
        CHECK(lightKindSpec(L.kind).integrate(L, p, n, GaussLegendre(kReferenceOrder), countedCosine, &c) == glm::dvec3(0.0));
        CHECK(integrateAbout(L, p, n, n, 1e-3, 1, countedCosine, &c) == glm::dvec3(0.0));
        CHECK(c.calls == 0);
      }
    // Every technique under the lights, on the twin, its reference and GL: the frame is the one
    // with no lights at all, to the bit.
    for (const Technique& t : techniques()) {
      if (t.family != "lighting") continue;
      CAPTURE(t.name);
      RenderJob job = test::defaultsJob(t, env, Camera{{0, 1.2f, 4.5f}, {0, 0.6f, 0}, 55}, 24, 16);
      job.lights = {L};
      job.drawLights = true;
      CHECK(shadedLights(job).empty());
      RenderJob none = job;
      none.lights = {};
      const Precomputed pre = precomputeFor(job);
      CHECK(renderCpu(job, pre).pixels == renderCpu(none, pre).pixels);
      if (t.reference) CHECK(renderCpu(job, pre, true).pixels == renderCpu(none, pre, true).pixels);
      GlRenderer gl("osmesa");
      CHECK(gl.render(job, pre).pixels == gl.render(none, pre).pixels);
      // A twin handed the light all the same (not through LightUse) stays finite.
      if (!t.lights.shades(L.kind)) continue;
      const std::vector<Light> raw{L};
      const CpuShader shade = t.cpu(ShadeInputs{job.params, pre, env, raw});
      for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)}) {
        Surface s{};
        s.position = glm::vec3(0.0f), s.normal = n, s.view = glm::normalize(glm::vec3(0, 1, 1));
        const glm::vec3 c = shade(s);
        CHECK((std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)));
      }
    }
  }
}

TEST_CASE("light kinds: every length and half edge is accepted at each bound as written - a hair past refused - and the app's save reads back") {
  const std::string dir = test::tmpDir("light-bounds");
  const std::string head = "[environment]\nfile = \"" + test::mediaPath("world/city.exr") + "\"\n[technique]\nname = \"lambert\"\n";
  int edges = 0;
  for (const LightKindSpec* k : lightKinds())
    for (const LightParam& p : k->params) {
      if (p.type != LightParam::Type::Length && p.type != LightParam::Type::Vector) continue;
      const Light example = exampleLight(k->kind);
      // The example with this parameter at length x (a vector along the example's own).
      const auto withLength = [&](double x) {
        std::string body = classroom::lightsToml({example});
        const size_t at = body.find(std::string("\n") + p.name + " = ") + 1, end = body.find('\n', at);
        char value[128];
        if (p.type == LightParam::Type::Length) {
          std::snprintf(value, sizeof value, "%.17g", x);
        } else {
          const glm::dvec3 d = glm::normalize(glm::dvec3(p.vec(example))) * x;
          std::snprintf(value, sizeof value, "[%.17g, %.17g, %.17g]", d.x, d.y, d.z);
        }
        body.replace(at, end - at, std::string(p.name) + " = " + value);
        return test::writeFile(dir + "/b.toml", head + body);
      };
      for (const double bound : {p.min, p.max}) {
        CAPTURE(std::string(k->name) + "." + p.name + " = " + std::to_string(bound));
        ++edges;
        const LabConfig c = loadConfig(withLength(bound), {}, registryCatalog());
        REQUIRE(c.lights.size() == 1);
        CHECK(checkLight(c.lights[0]) == "");  // as the app checks an edit: the float it holds is in
        // Saved by the app and read again: still accepted.
        const std::string saved = test::writeFile(dir + "/s.toml", head);
        classroom::saveLightsToConfig(saved, c.lights);
        CHECK(loadConfig(saved, {}, registryCatalog()).lights.size() == 1);
      }
      // Past each bound by 1e-10 of it (1000.0000001 for 1000), or by 1e-9 m below 0: refused, the
      // value shown as written.
      for (const double past : {p.min - std::max(p.min, 1.0) * 1e-9, p.max * (1.0 + 1e-10)}) {
        CAPTURE(std::string(k->name) + "." + p.name + " = " + std::to_string(past));
        const std::string e = test::errorOf([&] { loadConfig(withLength(past), {}, registryCatalog()); });
        CHECK(e.find(std::string("lights[0].") + p.name) != std::string::npos);
        if (past > 1.0) CHECK_MESSAGE(e.find("1000.0000001") != std::string::npos, e);
      }
    }
  CHECK(edges >= 8);  // radius of sphere, disc, tube; rect's half_u and half_v: at both ends
}
