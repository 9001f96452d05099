// The tube light (a capsule): its reference against Snyder's sphere where its ends meet, against
// brute force where it straddles the horizon, its own error, its centre irradiance far away, and
// its drawn shape from outside and inside.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "config/config.h"
#include "helpers.h"
#include "technique/registry.h"
#include "core/conventions.h"
#include "scene/lights.h"
#include "scene/lights/sphere.h"

using namespace shadelab;

namespace {

Light tube(glm::vec3 a, glm::vec3 b, float r) {
  Light L = exampleLight(LightKind::Tube);
  L.vertices = {a, b};
  L.radius = r;
  L.emission = glm::vec3(1.0f);
  deriveLight(L);
  return L;
}

glm::dvec3 cosineOf(const glm::dvec3& w, const void* c) {
  return glm::dvec3(std::max(glm::dot(*static_cast<const glm::dvec3*>(c), w), 0.0));
}

double irradiance(const Light& L, glm::dvec3 p, glm::dvec3 n, int quality) {
  return lightKindSpec(LightKind::Tube).integrate(L, p, n, GaussLegendre(kReferenceOrder * quality), cosineOf, &n).x;
}

// Brute force, independent of the reference's parametrisation: uniform directions in the cone
// bounding the capsule, each ray tested against it in double (its distance to the segment).
// se: its standard error.
double monteCarlo(const Light& L, glm::dvec3 p, glm::dvec3 n, int samples, double& se) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const glm::dvec3 a(L.vertices[0]), b(L.vertices[1]), c = 0.5 * (a + b);
  const double R = L.radius + 0.5 * glm::length(b - a), d = glm::length(c - p);
  const double cosMax = std::sqrt(1.0 - R * R / (d * d));
  const glm::dvec3 axis = (c - p) / d, t = glm::normalize(glm::cross(axis, glm::dvec3(0.3, 0.1, 1.0))), bt = glm::cross(axis, t);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - u(rng) * (1.0 - cosMax), phi = 2.0 * conv::kPiD * u(rng), s = std::sqrt(1.0 - z * z);
    const glm::dvec3 w = z * axis + s * (std::cos(phi) * t + std::sin(phi) * bt);
    if (glm::dot(n, w) <= 0.0) continue;
    // The ray hits the capsule when its distance to the segment gets below r: minimise over the
    // ray parameter by golden section (the distance is convex along the ray).
    double lo = 0.0, hi = 2.0 * (d + R);
    const auto dist = [&](double tr) {
      const glm::dvec3 q = p + tr * w;
      const double y = std::clamp(glm::dot(q - a, b - a) / glm::dot(b - a, b - a), 0.0, 1.0);
      return glm::length(q - (a + y * (b - a)));
    };
    for (int k = 0; k < 80; ++k) {
      const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
      if (dist(m1) < dist(m2)) hi = m2; else lo = m1;
    }
    if (dist(0.5 * (lo + hi)) < L.radius) {
      sum += glm::dot(n, w);
      sum2 += glm::dot(n, w) * glm::dot(n, w);
    }
  }
  const double omega = 2.0 * conv::kPiD * (1.0 - cosMax), mean = sum / samples;
  se = omega * std::sqrt(std::max(sum2 / samples - mean * mean, 0.0) / samples);
  return mean * omega;
}

}  // namespace

TEST_CASE("light kind tube: ends that meet are Snyder's sphere - above - straddling - below the horizon (1e-5)") {
  const glm::dvec3 n(0, 1, 0), p(0.0);
  double worst = 0.0;
  for (double deg : {0.0, 60.0, 85.0, 95.0, 110.0}) {
    const double th = deg * conv::kPiD / 180.0;
    const glm::vec3 c(float(2.0 * std::sin(th)), float(2.0 * std::cos(th)), 0.0f);
    const Light L = tube(c, c, 0.5f);
    const double d2 = 4.0, exact = sphereIrradianceExact(0.25 / d2, std::cos(th));
    const double got = irradiance(L, p, n, 1);
    const double err = std::abs(got - exact) / std::max(exact, 1e-3);
    worst = std::max(worst, err);
    CHECK_MESSAGE(err < 1e-5, deg << " deg: " << got << " against " << exact);
  }
  MESSAGE("tube with meeting ends against Snyder's sphere: worst relative error " << worst);
}

TEST_CASE("light kind tube: the reference against brute force (straddling - tilted) and its own error (quality 1 against 4)") {
  const glm::dvec3 n(0, 1, 0);
  struct C {
    const char* name;
    Light L;
    glm::dvec3 p;
  } cases[] = {
      {"overhead, across", tube({-0.6f, 1.0f, 0.0f}, {0.6f, 1.0f, 0.0f}, 0.1f), {0, 0, 0}},
      {"straddling the horizon", tube({0.4f, -0.3f, 0.8f}, {0.8f, 0.5f, 1.0f}, 0.15f), {0, 0, 0}},
      {"along the normal", tube({0.5f, 0.2f, 0.0f}, {0.5f, 1.5f, 0.0f}, 0.1f), {0, 0, 0}},
  };
  for (const C& c : cases) {
    const double q1 = irradiance(c.L, c.p, n, 1), q4 = irradiance(c.L, c.p, n, 4);
    double se;
    const double mc = monteCarlo(c.L, c.p, n, 400000, se);
    const double own = std::abs(q1 - q4) / q4, brute = std::abs(q4 - mc) / q4;
    MESSAGE(std::string(c.name) << ": E/L " << q4 << ", own error " << own << ", against brute force " << brute << " (its standard error " << se / q4 << ")");
    CHECK(own < 1e-4);
    CHECK(std::abs(q4 - mc) < 4.0 * se);  // 4e5 samples in the bounding cone: 0.4% to 0.8% standard error
  }
}

TEST_CASE("light kind tube: the seed's centre irradiance (projected area / d^2) is the reference far away and facing") {
  const glm::vec3 n(0, 1, 0);
  for (float d : {10.0f, 30.0f}) {
    const Light L = tube({-0.5f, d, 0.0f}, {0.5f, d, 0.0f}, 0.1f);
    glm::vec3 l;
    const double seed = lightCentreIrradiance(L, glm::vec3(0.0f), n, l).x;
    const double ref = irradiance(L, glm::dvec3(0.0), glm::dvec3(n), 1);
    CHECK_MESSAGE(std::abs(seed - ref) / ref < 0.2f / (d * d) + 1e-4, d << " m: " << seed << " against " << ref);
  }
  // On a surface inside the capsule: pi, as the sphere's.
  const Light L = tube({-0.5f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f}, 0.3f);
  glm::vec3 l;
  CHECK(lightCentreIrradiance(L, L.position, n, l).x == doctest::Approx(conv::kPi));
}

TEST_CASE("light kind tube: the drawn capsule - the body - each cap - parallel rays - from inside") {
  const LightKindSpec& k = lightKindSpec(LightKind::Tube);
  const Light L = tube({-1.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, 0.5f);
  float t;
  glm::vec3 radiance;
  REQUIRE(k.intersect(L, {0.0f, 3.0f, 0.0f}, {0, -1, 0}, t, radiance));  // the body
  CHECK(t == doctest::Approx(2.5f));
  REQUIRE(k.intersect(L, {3.0f, 0.0f, 0.0f}, {-1, 0, 0}, t, radiance));  // along the axis: the cap's apex
  CHECK(t == doctest::Approx(1.5f));
  REQUIRE(k.intersect(L, {1.3f, 3.0f, 0.0f}, {0, -1, 0}, t, radiance));  // a cap beyond the end
  CHECK(t == doctest::Approx(3.0f - std::sqrt(0.25f - 0.09f)));
  CHECK_FALSE(k.intersect(L, {1.6f, 3.0f, 0.0f}, {0, -1, 0}, t, radiance));  // past the cap
  CHECK_FALSE(k.intersect(L, {0.0f, 0.6f, 0.0f}, {1, 0, 0}, t, radiance));   // parallel, above the body
  REQUIRE(k.intersect(L, {0.0f, 0.0f, 0.0f}, {0, 1, 0}, t, radiance));       // from inside: the exit
  CHECK(t == doctest::Approx(0.5f));
  CHECK(radiance == L.emission);
}

TEST_CASE("light kind tube: config - ends are required as two points") {
  const auto read = [](const std::string& name, const std::string& lights) {
    const std::string p = test::writeFile(test::tmpDir("tube-" + name) + "/c.toml",
                                          "[environment]\nfile = \"x.exr\"\n[technique]\nname = \"lambert\"\n" + lights);
    return loadConfig(p, {}, registryCatalog());
  };
  const LabConfig c = read("ok", "[[lights]]\nkind = \"tube\"\nends = [[0, 1, 0], [1, 1, 0]]\nradius = 0.1\nradiance = 2\n");
  REQUIRE(c.lights.size() == 1);
  CHECK(c.lights[0].kind == LightKind::Tube);
  CHECK(c.lights[0].position == glm::vec3(0.5f, 1.0f, 0.0f));
  const std::string one = test::errorOf([&] { read("one", "[[lights]]\nkind = \"tube\"\nends = [[0, 1, 0]]\nradius = 0.1\n"); });
  CHECK_MESSAGE(one.find("ends") != std::string::npos, one);
  const std::string none = test::errorOf([&] { read("none", "[[lights]]\nkind = \"tube\"\nradius = 0.1\n"); });
  CHECK_MESSAGE(none.find("ends") != std::string::npos, none);
}
