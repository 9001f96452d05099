// Lights and the lighting techniques: the closed forms against the quadrature reference, the
// reference against brute force, and the cases where methods fail (stability, energy).
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "scene/lights/sphere.h"
#include "config/config.h"
#include "render/frame.h"
#include "helpers.h"
#include "technique/registry.h"
#include "core/conventions.h"
#include "core/paths.h"

using namespace shadelab;

namespace {

constexpr double kPi = conv::kPiD;

Light sphereLight(glm::vec3 c, float r, float radiance = 1.0f) {
  return Light{LightKind::Sphere, c, {0, 1, 0}, r, glm::vec3(radiance)};
}

// A light at distance d whose centre is theta from the normal +Y, seen from the origin.
glm::vec3 atAngle(double theta, double d) { return glm::vec3(d * std::sin(theta), d * std::cos(theta), 0.0); }

glm::vec3 evalTechnique(const std::string& name, const std::vector<Light>& lights, glm::vec3 p, glm::vec3 n,
                        glm::vec3 v, bool reference = false, ParamValues* params = nullptr) {
  const Technique& t = findTechnique(name);
  const ParamValues defaults(t.params);
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
  const std::vector<Light> shaded = t.lights.filter(lights);  // as the render paths hand them (render/frame.h)
  // A technique with a precompute (ltc's tables) gets it as a frame would.
  RenderJob job;
  job.technique = &t;
  job.params = params ? *params : defaults;
  job.env = &env;
  job.lights = lights;
  const Precomputed pre = t.precompute ? precomputeFor(job) : Precomputed();
  const ShadeInputs in{params ? *params : defaults, pre, env, shaded};
  Surface s{};
  s.position = p;
  s.normal = glm::normalize(n);
  s.view = glm::normalize(v);
  return (reference ? t.reference : t.cpu)(in)(s);
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Brute force, independent of both closed forms and of the quadrature's parametrisation:
// uniform directions in a cone bounding the light (its bounding sphere), each ray tested
// against the light.
double monteCarloIrradiance(const Light& L, glm::dvec3 p, glm::dvec3 n, int samples) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 toC = glm::dvec3(L.position) - p, a = glm::normalize(toC);
  const double cosMax = std::sqrt(1.0 - double(L.radius) * L.radius / glm::dot(toC, toC));
  const glm::dvec3 t = glm::normalize(glm::cross(a, std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
  const glm::dvec3 bt = glm::cross(a, t);
  double sum = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - u(rng) * (1.0 - cosMax), phi = 2.0 * kPi * u(rng), s = std::sqrt(1.0 - z * z);
    const glm::dvec3 w = z * a + s * (std::cos(phi) * t + std::sin(phi) * bt);
    const double cosN = glm::dot(n, w);
    if (cosN <= 0.0) continue;
    const glm::dvec3 c(L.position);
    bool hit = false;
    if (L.kind == LightKind::Sphere) {
      const double b = glm::dot(c - p, w), h = b * b - (glm::dot(c - p, c - p) - double(L.radius) * L.radius);
      hit = h >= 0.0 && b + std::sqrt(h) > 0.0;
    } else {
      const glm::dvec3 m(L.direction);
      const double denom = glm::dot(w, m);
      if (denom < 0.0) {  // towards the lit face
        const double t = glm::dot(c - p, m) / denom;
        hit = t > 0.0 && glm::length(p + t * w - c) <= L.radius;
      }
    }
    if (hit) sum += cosN;
  }
  return sum * 2.0 * kPi * (1.0 - cosMax) / samples * L.emission.x;
}

}  // namespace

// The techniques under the scene's [[lights]], from the registry: the lighting family's with a
// reference (lambert-directional has its own light and is exact), so a new one is tested here
// without an edit.
static std::vector<std::string> sceneLightTechniques() {
  std::vector<std::string> out;
  for (const Technique& t : techniques())
    if (t.family == "lighting" && t.reference) out.push_back(t.name);
  return out;
}

TEST_CASE("light kind sphere: the closed form equals the quadrature to 1e-5 relative - 0 to past 90 deg + sigma") {
  const GaussLegendre fine(64);
  for (double sigmaDeg : {1.0, 5.0, 20.0, 45.0, 70.0, 85.0}) {
    const double sigma = sigmaDeg * kPi / 180.0, d = 3.0, r = float(d * std::sin(sigma));  // as the Light holds it
    double worst = 0.0, worstTheta = 0.0;
    const double eMax = kPi * std::sin(sigma) * std::sin(sigma);
    for (double thetaDeg = 0.0; thetaDeg <= 90.0 + sigmaDeg + 5.0; thetaDeg += 0.25) {
      const double theta = thetaDeg * kPi / 180.0;
      const Light L = sphereLight(atAngle(theta, d), float(r));
      const glm::dvec3 p(0.0), n(0, 1, 0), c(atAngle(theta, d));
      const double ref = referenceIrradiance(std::vector<Light>{L}, p, n, fine).x;
      // The closed form from the exact geometry (double), as the CPU twin calls it.
      const double closed = sphereIrradianceExact((r * r) / glm::dot(c, c), glm::dot(n, c) / glm::length(c));
      CAPTURE(sigmaDeg);
      CAPTURE(thetaDeg);
      REQUIRE(std::isfinite(ref));
      REQUIRE(std::isfinite(closed));
      if (thetaDeg > 90.0 + sigmaDeg + 0.01) {
        CHECK(closed == 0.0);
        CHECK(ref == 0.0);
        continue;
      }
      // Relative error, with a floor of 1e-9 of the peak: the last sliver above the horizon
      // holds ~1e-12 of the light, where both sides are rounding noise.
      const double rel = std::abs(closed - ref) / std::max(ref, 1e-9 * eMax);
      if (rel > worst) worst = rel, worstTheta = thetaDeg;
      CHECK(rel < 1e-5);
    }
    MESSAGE("sigma " << sigmaDeg << " deg: worst relative difference " << worst << " at theta " << worstTheta << " deg");
  }
}

TEST_CASE("sphere-light-exact: its float twins (CPU and the GLSL's arithmetic) stay within 2e-5 of the reference") {
  // The pixel diffs compare GLSL with the CPU twin; this bounds the twin against the integral
  // where the light is more than 1e-3 of its peak (float rounding, measured 1e-6).
  const GaussLegendre fine(64);
  double worst = 0.0;
  for (double sigmaDeg : {5.0, 30.0, 60.0})
    for (double thetaDeg = 0.0; thetaDeg <= 90.0 + sigmaDeg; thetaDeg += 1.0) {
      const double sigma = sigmaDeg * kPi / 180.0, theta = thetaDeg * kPi / 180.0, d = 2.0;
      const std::vector<Light> L{sphereLight(atAngle(theta, d), float(d * std::sin(sigma)))};
      const double ref = referenceIrradiance(L, glm::dvec3(0), glm::dvec3(0, 1, 0), fine).x;
      const double twin = evalTechnique("sphere-light-exact", L, glm::vec3(0), {0, 1, 0}, {0, 1, 0}).x;
      if (ref < 1e-3 * kPi * std::sin(sigma) * std::sin(sigma)) continue;
      worst = std::max(worst, std::abs(twin - ref) / ref);
    }
  MESSAGE("sphere-light-exact (float twin) worst relative error " << worst);
  CHECK(worst < 2e-5);
}

TEST_CASE("reference: known closed cases - brute force where the horizon clips - and convergence") {
  const GaussLegendre rule(kReferenceOrder), fine(64);
  const glm::dvec3 p(0.0), up(0, 1, 0);
  // A cap wholly above the horizon: E = pi sin^2(sigma) cos(theta) L (the cap's vector irradiance).
  const std::vector<Light> s{sphereLight(atAngle(0.6, 2.0), 0.5f, 2.0f)};
  CHECK(referenceIrradiance(s, p, up, rule).x == doctest::Approx(2.0 * kPi * 0.0625 * std::cos(0.6)).epsilon(1e-6));
  // A disc facing the point on its axis: E = pi L r^2 / (r^2 + h^2).
  const std::vector<Light> disc{{LightKind::Disc, {0, 2, 0}, {0, -1, 0}, 0.7f, glm::vec3(3.0f)}};
  CHECK(referenceIrradiance(disc, p, up, rule).x == doctest::Approx(3.0 * kPi * 0.49 / (0.49 + 4.0)).epsilon(1e-6));
  // The back of a one-sided disc gives nothing.
  const std::vector<Light> back{{LightKind::Disc, {0, 2, 0}, {0, 1, 0}, 0.7f, glm::vec3(3.0f)}};
  CHECK(referenceIrradiance(back, p, up, rule).x == 0.0);
  // Horizon-clipped sphere and tilted, clipped disc against brute-force ray casting (4e6 rays
  // in a bounding cone: about 0.05% standard error, checked to 4 of them).
  const Light clippedSphere = sphereLight({1.5f, 0.2f, 0.3f}, 0.6f);
  const Light clippedDisc{LightKind::Disc, {1.2f, 0.1f, -0.4f}, glm::normalize(glm::vec3(-1, 0.3f, 0.5f)), 0.8f, glm::vec3(1.0f)};
  for (const Light& L : {clippedSphere, clippedDisc}) {
    CAPTURE(lightKindName(L.kind));
    const double q = referenceIrradiance(std::vector<Light>{L}, p, up, rule).x;
    const double mc = monteCarloIrradiance(L, p, up, 4000000);
    MESSAGE(std::string(lightKindName(L.kind)) << " clipped: quadrature " << q << ", brute force " << mc);
    CHECK(q == doctest::Approx(mc).epsilon(2e-3));
  }
  // kReferenceOrder against 64 nodes at random points and normals under the default rig.
  std::mt19937 rng(11);
  std::normal_distribution<float> g;
  double worst = 0.0;
  const std::vector<Light> rig = defaultLightRig();
  for (int i = 0; i < 300; ++i) {
    const glm::dvec3 q(g(rng) * 0.7, g(rng) * 0.7, g(rng) * 0.7), n = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
    const glm::dvec3 a = referenceIrradiance(rig, q, n, rule), b = referenceIrradiance(rig, q, n, fine);
    if (b.y > 1e-3) worst = std::max(worst, std::abs(a.y - b.y) / b.y);
  }
  MESSAGE("reference with " << kReferenceOrder << " nodes vs 64: worst relative difference " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("light-vector: two equal lights on opposite sides cancel (e = 0) while the true irradiance is not 0") {
  const std::vector<Light> pair{sphereLight({-2, 0, 0}, 0.5f, 4.0f), sphereLight({2, 0, 0}, 0.5f, 4.0f)};
  for (glm::vec3 n : {glm::vec3(0, 1, 0), glm::vec3(1, 0, 0), glm::normalize(glm::vec3(1, 1, 0))}) {
    const glm::vec3 lv = evalTechnique("light-vector", pair, glm::vec3(0), n, n);
    const glm::vec3 ref = evalTechnique("light-vector", pair, glm::vec3(0), n, n, true);
    const glm::vec3 lambert = evalTechnique("sphere-light-exact", pair, glm::vec3(0), n, n);
    CAPTURE(n.x);
    CAPTURE(n.y);
    CHECK(finite(lv));
    CHECK(std::abs(lv.x) < 1e-6f);  // e(p) = 0: the technique sees no light at all
    CHECK(ref.x > 0.05f);
    CHECK(lambert.x == doctest::Approx(ref.x).epsilon(1e-4));
    MESSAGE("n = (" << n.x << ", " << n.y << "): light vector E = " << lv.x << ", exact E = " << ref.x
                    << ": relative error " << std::abs(lv.x - ref.x) / ref.x);
  }
}

TEST_CASE("light-vector: exact per channel while every light is above the horizon - the colour variant is not") {
  const std::vector<Light> two{{LightKind::Sphere, {1, 3, 0}, {0, 1, 0}, 0.3f, {4, 0.5f, 0.5f}},
                               {LightKind::Sphere, {-1, 3, 0.5f}, {0, 1, 0}, 0.3f, {0.5f, 0.5f, 4}}};
  const Technique& t = findTechnique("light-vector");
  ParamValues perChannel(t.params), single(t.params);
  single.set("per_channel", false);
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 1, 0));
  const glm::vec3 ref = evalTechnique("light-vector", two, glm::vec3(0), n, n, true);
  const glm::vec3 a = evalTechnique("light-vector", two, glm::vec3(0), n, n, false, &perChannel);
  const glm::vec3 b = evalTechnique("light-vector", two, glm::vec3(0), n, n, false, &single);
  for (int c = 0; c < 3; ++c) CHECK(a[c] == doctest::Approx(ref[c]).epsilon(1e-5));
  CHECK(std::abs(b.x - ref.x) / ref.x > 1e-3);  // one hue for both lights
  MESSAGE("colour variant: red " << b.x << " blue " << b.z << " vs exact " << ref.x << ", " << ref.z);
}

TEST_CASE("lit techniques under a sphere light where methods fail: inside - on the surface - below the horizon - r -> 0 - r = 0 - L = 0") {
  const glm::vec3 p(0), up(0, 1, 0);
  const std::vector<std::string> names = sceneLightTechniques();
  CHECK(names.size() >= 7);
  struct Case {
    const char* what;
    Light light;
  };
  const Case cases[] = {
      {"inside (d = 0.5 r)", sphereLight({0.25f, 0.2f, 0}, 0.64f, 2)},
      {"at the centre", sphereLight({0, 0, 0}, 0.5f, 2)},
      {"on the surface", sphereLight({0, 0.5f, 0}, 0.5f, 2)},
      {"wholly below the horizon", sphereLight({0.3f, -2, 0}, 0.5f, 2)},
      {"r = 1e-6", sphereLight({1, 2, 0}, 1e-6f, 2)},
      {"r = 1e-30 (r^2 underflows)", sphereLight({1, 2, 0}, 1e-30f, 2)},
      {"r = 0", sphereLight({1, 2, 0}, 0, 2)},
      {"L = 0", sphereLight({1, 2, 0}, 0.5f, 0)},
  };
  for (const Case& c : cases)
    for (const std::string& name : names)
      for (glm::vec3 n : {up, -up, glm::vec3(1, 0, 0)}) {
        CAPTURE(c.what);
        CAPTURE(name);
        const std::vector<Light> L{c.light};
        CHECK(finite(evalTechnique(name, L, p, n, n)));
        CHECK(finite(evalTechnique(name, L, p, n, n, true)));
      }
  // Documented values: inside, pi L from every side; on the surface, a half-space of light,
  // pi L (1 + cos)/2; below the horizon 0; r = 0 or L = 0: 0.
  auto exact = [&](const Light& L, glm::vec3 n) { return evalTechnique("sphere-light-exact", {L}, p, n, n).x; };
  auto ref = [&](const Light& L, glm::vec3 n) { return evalTechnique("sphere-light-exact", {L}, p, n, n, true).x; };
  CHECK(exact(cases[0].light, up) == doctest::Approx(2 * kPi));
  CHECK(ref(cases[0].light, -up) == doctest::Approx(2 * kPi).epsilon(1e-6));
  CHECK(exact(cases[1].light, up) == doctest::Approx(2 * kPi));
  CHECK(exact(cases[2].light, up) == doctest::Approx(2 * kPi));  // facing into the light
  CHECK(ref(cases[2].light, up) == doctest::Approx(2 * kPi).epsilon(1e-6));
  CHECK(exact(cases[2].light, glm::vec3(1, 0, 0)) == doctest::Approx(kPi).epsilon(1e-6));
  CHECK(ref(cases[2].light, glm::vec3(1, 0, 0)) == doctest::Approx(kPi).epsilon(1e-5));
  CHECK(exact(cases[2].light, -up) == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(exact(cases[3].light, up) == 0.0f);
  CHECK(ref(cases[3].light, up) == 0.0f);
  CHECK(exact(cases[6].light, up) == 0.0f);
  CHECK(exact(cases[7].light, up) == 0.0f);
  // r -> 0: the sphere becomes a point light of intensity pi r^2 L, and the seed becomes exact.
  for (float r : {1e-2f, 1e-4f, 1e-6f}) {
    const Light L = sphereLight({1, 2, 0}, r, 2);
    const double point = kPi * r * r * 2 / 5.0 * (2 / std::sqrt(5.0));
    CHECK(exact(L, up) == doctest::Approx(point).epsilon(1e-4));
    CHECK(evalTechnique("sphere-light-seed", {L}, p, up, up).x == doctest::Approx(point).epsilon(1e-5));
  }
}

TEST_CASE("wrap-lighting: energy over all normals is (1 + c_wrap) times the cosine's - measured") {
  // One directional light; integrate E over the sphere of normals (Fibonacci points).
  const std::vector<Light> sun{{LightKind::Directional, {}, {0, 1, 0}, 0, glm::vec3(1.0f)}};
  const Technique& t = findTechnique("wrap-lighting");
  const int N = 200000;
  auto total = [&](float c) {
    ParamValues p(t.params);
    p.set("c_wrap", c);
    double sum = 0.0;
    for (int i = 0; i < N; ++i) {
      const double y = 1.0 - (2.0 * i + 1.0) / N, s = std::sqrt(1.0 - y * y), phi = i * 2.399963229728653;
      const glm::vec3 n(s * std::cos(phi), y, s * std::sin(phi));
      sum += evalTechnique("wrap-lighting", sun, glm::vec3(0), n, n, false, &p).x;
    }
    return sum * 4.0 * kPi / N;
  };
  const double lambert = total(0.0f);
  CHECK(lambert == doctest::Approx(kPi).epsilon(1e-4));  // integral of max(cos, 0) over the sphere
  for (float c : {-0.9f, -0.5f, 0.25f, 0.5f, 1.0f}) {
    const double ratio = total(c) / lambert;
    MESSAGE("c_wrap " << c << ": reflected energy " << ratio << " x Lambert's (" << 100.0 * (ratio - 1.0) << "%)");
    CHECK(ratio == doctest::Approx(1.0 + c).epsilon(1e-3));
  }
}

TEST_CASE("BRDFs: normalised Phong's lobe reflects rho_s at normal incidence - reference -> twin as r -> 0") {
  const GaussLegendre rule(64);
  // A white furnace of directions with rho = 0, rho_s = 1: integrate f cos over the hemisphere.
  for (const char* name : {"phong", "blinn-phong"}) {
    const Technique& t = findTechnique(name);
    ParamValues p(t.params);
    p.set("albedo", glm::vec3(0.0f));
    p.set("specular", glm::vec3(1.0f));
    p.set("ambient_radiance", glm::vec3(0.0f));
    // A sphere light around the point (inside it: radiance 1 from every direction) is a furnace.
    const std::vector<Light> furnace{sphereLight({0, 0, 0}, 10.0f, 1.0f)};
    const glm::vec3 up(0, 1, 0);
    const float albedo = evalTechnique(name, furnace, glm::vec3(0), up, up, true, &p).x;
    MESSAGE(std::string(name) << ": directional albedo of the lobe at normal incidence " << albedo);
    if (std::string(name) == "phong") CHECK(albedo == doctest::Approx(1.0).epsilon(1e-4));
    else CHECK(std::abs(albedo - 1.0f) < 0.1f);  // (s + 8)/(8 pi) is an approximate normalisation
  }
  // A small sphere light is a point light: the reference's integral of the BRDF over it tends
  // to the twin's f(l, v) E_L cos.
  for (const char* name : {"lambert", "phong", "blinn-phong"}) {
    const std::vector<Light> tiny{sphereLight({1.0f, 2.0f, 0.5f}, 1e-3f, 1e5f)};
    const glm::vec3 n = glm::normalize(glm::vec3(0.2f, 1, 0.1f)), v = glm::normalize(glm::vec3(-0.3f, 1, 0.2f));
    const glm::vec3 twin = evalTechnique(name, tiny, glm::vec3(0), n, v);
    const glm::vec3 ref = evalTechnique(name, tiny, glm::vec3(0), n, v, true);
    CAPTURE(name);
    CHECK(ref.x == doctest::Approx(twin.x).epsilon(1e-4));
  }
}

TEST_CASE("config: [[lights]] are read and checked - default.toml lists the default rig") {
  const TechniqueCatalog cat = registryCatalog();
  const LabConfig def = loadConfig(shadelab::dataDir() + "/config/default.toml", {}, cat);
  const std::vector<Light> rig = defaultLightRig();
  REQUIRE(def.lights.size() == rig.size());
  for (size_t i = 0; i < rig.size(); ++i) {
    CHECK(def.lights[i].kind == rig[i].kind);
    CHECK(glm::length(def.lights[i].position - rig[i].position) < 1e-6f);
    CHECK(glm::length(def.lights[i].direction - rig[i].direction) < 1e-6f);
    CHECK(def.lights[i].radius == rig[i].radius);
    CHECK(glm::length(def.lights[i].emission - rig[i].emission) < 1e-5f);
  }
  const std::string dir = test::tmpDir("lights");
  const std::string env = test::mediaPath("world/city.exr");
  auto cfg = [&](const std::string& body) {
    return test::writeFile(dir + "/c.toml", body + "[environment]\nfile = \"" + env + "\"\n[technique]\nname = \"lambert\"\n");
  };
  CHECK(loadConfig(cfg(""), {}, cat).lights.size() == rig.size());  // no key: the default rig
  CHECK(loadConfig(cfg("lights = []\n"), {}, cat).lights.empty());
  const LabConfig one = loadConfig(
      cfg("[[lights]]\nkind = \"point\"\nposition = [0, 2, 0]\nintensity = 3\ncolor = [1, 0.5, 0]\n"), {}, cat);
  REQUIRE(one.lights.size() == 1);
  CHECK(one.lights[0].emission == glm::vec3(3, 1.5f, 0));
  CHECK(test::errorOf([&] { loadConfig(cfg("[[lights]]\nkind = \"disc\"\nposition = [0, 2, 0]\nradius = 1\nradiance = 2\n"), {}, cat); })
            .find("c.toml:1:1: lights[0] (a disc light) needs normal") != std::string::npos);
  CHECK(test::errorOf([&] { loadConfig(cfg("[[lights]]\nkind = \"sphere\"\nposition = [0, 2, 0]\nradius = -1\n"), {}, cat); })
            .find("c.toml:4:10: lights[0].radius = -1 is out of range") != std::string::npos);
  CHECK(test::errorOf([&] { loadConfig(cfg("[[lights]]\nkind = \"point\"\nposition = [0, 2, 0]\nradiance = 1\n"), {}, cat); })
            .find("c.toml:4:1: unknown key 'lights[0].radiance'") != std::string::npos);
  CHECK(test::errorOf([&] { loadConfig(cfg("[params.wrap-lighting]\nc_wrap = -1.0\n"), {}, cat); })
            .find("c.toml:2:10: params.wrap-lighting.c_wrap = -1 is out of range") != std::string::npos);
  std::string nine;
  for (int i = 0; i < 9; ++i) nine += "[[lights]]\nkind = \"point\"\nposition = [0, 2, 0]\n";
  CHECK(test::errorOf([&] { loadConfig(cfg(nine), {}, cat); }).find("at most 8") != std::string::npos);
}

TEST_CASE("reference: the BRDF references have converged at kReferenceOrder (against 96 nodes)") {
  // Sharp lobes (Blinn-Phong s = 128) under the default rig, on the unit sphere seen from +Z.
  const std::vector<Light> rig = defaultLightRig();
  const GaussLegendre rule(kReferenceOrder), fine(96);
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  for (const char* name : {"phong", "blinn-phong"}) {
    const Technique& t = findTechnique(name);
    const ParamValues params(t.params);
    struct Ctx {
      glm::dvec3 n, v, albedo, specular;
      double exponent;
      bool blinn;
    };
    const LightIntegrand f = [](const glm::dvec3& w, const void* c) {
      const Ctx& x = *static_cast<const Ctx*>(c);
      const double cosN = std::max(glm::dot(x.n, w), 0.0);
      double lobe;
      if (x.blinn) {
        const glm::dvec3 h = glm::normalize(w + x.v);
        lobe = (x.exponent + 8) / (8 * kPi) * std::pow(std::max(glm::dot(x.n, h), 0.0), x.exponent);
      } else {
        const glm::dvec3 r = 2.0 * glm::dot(x.n, x.v) * x.n - x.v;
        lobe = (x.exponent + 2) / (2 * kPi) * std::pow(std::max(glm::dot(r, w), 0.0), x.exponent);
      }
      return (x.albedo / kPi + x.specular * lobe) * cosN;
    };
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const glm::dvec3 n = glm::normalize(glm::dvec3(g(rng), g(rng), std::abs(g(rng))));
      const glm::dvec3 v = glm::normalize(glm::dvec3(0, 0.6, 3.2) - n);
      const Ctx ctx{n, v, glm::dvec3(params.vec("albedo")), glm::dvec3(params.vec("specular")), params.real("exponent"),
                    std::string(name) == "blinn-phong"};
      const glm::dvec3 a = integrateLights(rig, n, n, rule, f, &ctx), b = integrateLights(rig, n, n, fine, f, &ctx);
      if (b.y > 1e-3) worst = std::max(worst, std::abs(a.y - b.y) / b.y);
      // The technique's own reference agrees with this independent integrand.
      Surface s{};
      s.position = glm::vec3(n);
      s.normal = glm::vec3(n);
      s.view = glm::vec3(v);
      const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
      const Precomputed pre;
      const glm::vec3 tech = t.reference(ShadeInputs{params, pre, env, rig})(s) - params.vec("ambient_reflectance") * params.vec("ambient_radiance");
      CHECK(tech.y == doctest::Approx(a.y).epsilon(1e-5));
    }
    MESSAGE(std::string(name) << " reference with " << kReferenceOrder << " nodes vs 96: worst relative difference " << worst);
    // Measured 1.3e-7 (Phong) and 1.2e-4 (Blinn-Phong, s = 128): three orders below the errors
    // these references measure (tens of percent, shadelab bench lights).
    CHECK(worst < 5e-4);
  }
}

TEST_CASE("lit techniques under point - directional and on-axis disc lights: the centre form is exact - twins equal references") {
  const std::vector<Light> delta{{LightKind::Point, {1, 2, 0.5f}, {0, 1, 0}, 0, {3, 2, 1}},
                                 {LightKind::Directional, {}, glm::normalize(glm::vec3(-1, 2, 1)), 0, {1, 1, 2}}};
  const glm::vec3 n = glm::normalize(glm::vec3(0.1f, 1, 0.2f)), v = glm::normalize(glm::vec3(-0.4f, 1, 0.3f));
  // Every technique under the scene's lights (the sphere-light ones see none of these: 0 = 0).
  for (const std::string& name : sceneLightTechniques()) {
    CAPTURE(name);
    ParamValues p(findTechnique(name).params);
    if (name == "wrap-lighting") p.set("c_wrap", 0.0f);  // wrap 0 is the cosine
    const glm::vec3 twin = evalTechnique(name, delta, glm::vec3(0), n, v, false, &p);
    const glm::vec3 ref = evalTechnique(name, delta, glm::vec3(0), n, v, true, &p);
    for (int c = 0; c < 3; ++c) CHECK(twin[c] == doctest::Approx(ref[c]).epsilon(1e-5));
  }
  // A facing disc on its axis: pi L r^2 / (r^2 + d^2), for the twin's centre form and the quadrature.
  const std::vector<Light> disc{{LightKind::Disc, {0, 1.5f, 0}, {0, -1, 0}, 0.6f, glm::vec3(2.0f)}};
  const glm::vec3 up(0, 1, 0);
  const float want = float(2.0 * kPi * 0.36 / (0.36 + 2.25));
  CHECK(evalTechnique("light-vector", disc, glm::vec3(0), up, up).x == doctest::Approx(want).epsilon(1e-5));
  CHECK(evalTechnique("light-vector", disc, glm::vec3(0), up, up, true).x == doctest::Approx(want).epsilon(1e-5));
}
