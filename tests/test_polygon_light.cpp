// The polygon and rect light kinds (src/scene/lights/polygon.cpp, rect.cpp): Lambert's edge
// formula against a closed form and against an integration that shares nothing with it, the
// horizon clip, the lit side, and the config's refusals of shapes the formula cannot take.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "config/config.h"
#include "core/conventions.h"
#include "helpers.h"
#include "scene/lights/polygon.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {
// E/L by brute force over the solid angle: the hemisphere about n in (cos theta, phi), midpoint
// rule on an N x 4N grid, each direction tested against the polygon's plane and edges. Shares
// nothing with Lambert's formula or the clip; its error falls as 1/N^2 away from the edges and
// as 1/N at them (the indicator), so it is run at two N and the difference bounds it.
double bruteForce(const std::vector<glm::dvec3>& v, glm::dvec3 p, glm::dvec3 n, int N) {
  const glm::dvec3 t = glm::normalize(glm::cross(std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), n));
  const glm::dvec3 b = glm::cross(n, t);
  const glm::dvec3 m = glm::cross(v[1] - v[0], v[2] - v[0]);
  double sum = 0.0;
  const int M = 4 * N;
  for (int i = 0; i < N; ++i) {
    // cos theta = u^2 spends the samples near the horizon, where the clip matters.
    const double s = (i + 0.5) / N, c = s * s, dc = 2.0 * s / N, sn = std::sqrt(1.0 - c * c);
    for (int j = 0; j < M; ++j) {
      const double phi = 2.0 * conv::kPiD * (j + 0.5) / M;
      const glm::dvec3 w = sn * std::cos(phi) * t + sn * std::sin(phi) * b + c * n;
      const double dn = glm::dot(w, m);
      if (std::abs(dn) < 1e-300) continue;
      const double tt = glm::dot(v[0] - p, m) / dn;
      if (!(tt > 0.0)) continue;
      const glm::dvec3 q = p + tt * w;
      bool in = true;
      for (size_t k = 0; k < v.size() && in; ++k)
        in = glm::dot(glm::cross(v[(k + 1) % v.size()] - v[k], q - v[k]), m) >= 0.0;
      if (in) sum += c * dc * (2.0 * conv::kPiD / M);
    }
  }
  return sum;
}

Light polygonLight(std::vector<glm::vec3> vertices, bool twoSided = false) {
  Light L = exampleLight(LightKind::Polygon);
  L.vertices = std::move(vertices);
  L.twoSided = twoSided;
  deriveLight(L);
  return L;
}

std::string configError(const std::string& lights) {
  const std::string path = test::writeFile(test::tmpDir("polygon-light") + "/c.toml",
                                           "[environment]\nfile = \"" + test::mediaPath("world/city.exr") +
                                               "\"\n[technique]\nname = \"lambert\"\n" + lights);
  return test::errorOf([&] { loadConfig(path, {}, registryCatalog()); });
}
}  // namespace

TEST_CASE("light kind polygon: a square parallel above a point gives the closed-form form factor") {
  // Four corner rectangles (Howell's catalogue, C-11): F = (4/pi) X/sqrt(1+X^2) atan(X/sqrt(1+X^2)),
  // X = a/h, for a square of side 2a centred at height h; E/L = pi F.
  const double a = 0.7, h = 1.3, X = a / h, s = std::sqrt(1.0 + X * X);
  const double F = 4.0 / conv::kPiD * X / s * std::atan(X / s);
  const std::vector<glm::dvec3> sq = {{-a, h, -a}, {-a, h, a}, {a, h, a}, {a, h, -a}};
  const double E = polygonIrradiance(sq, glm::dvec3(0.0), glm::dvec3(0, 1, 0));
  MESSAGE("square a = 0.7, h = 1.3: F = " << F << ", Lambert's formula E/(pi L) = " << E / conv::kPiD);
  CHECK(std::abs(E / conv::kPiD - F) < 1e-12);
  // The rect kind with the same square, seen from below (its lit side): the same.
  Light R = exampleLight(LightKind::Rect);
  R.position = {0.0f, float(h), 0.0f}, test::setHalfEdges(R, {float(a), 0, 0}, {0, 0, float(a)});
  deriveLight(R);
  REQUIRE(checkLight(R) == "");
  CHECK(glm::dot(R.direction, glm::vec3(0, -1, 0)) > 0.999f);
  CHECK(std::abs(lightKindSpec(LightKind::Rect).exactIrradiance(R, glm::dvec3(0.0), glm::dvec3(0, 1, 0)) - E) < 1e-6 * E);
}

TEST_CASE("light kind polygon: Lambert's formula with the horizon clip against brute force over the hemisphere") {
  // Lights straddling the horizon, wholly above, grazing and wholly below it, and the pentagon a
  // quad becomes when one corner dips under the horizon.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<glm::dvec3> base = {{-0.5, 0.0, -0.3}, {0.6, 0.0, -0.4}, {0.7, 0.0, 0.5}, {-0.2, 0.0, 0.6}, {-0.6, 0.0, 0.2}};
  double worst = 0.0, bound = 0.0;
  int straddling = 0, below = 0;
  for (int c = 0; c < 24; ++c) {
    // A tilted copy of the pentagon somewhere around p = 0.
    const glm::dvec3 axis = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
    const double ang = 3.0 * u(rng);
    const glm::dvec3 off(u(rng), 0.6 * u(rng) + 0.4, u(rng));
    std::vector<glm::dvec3> v;
    for (const glm::dvec3& x : base) {
      const glm::dvec3 r = x * std::cos(ang) + glm::cross(axis, x) * std::sin(ang) + axis * glm::dot(axis, x) * (1 - std::cos(ang));
      v.push_back(r + off);
    }
    const glm::dvec3 n(0, 1, 0);
    int up = 0;
    for (const glm::dvec3& x : v) up += x.y > 0.0;
    straddling += up > 0 && up < int(v.size());
    below += up == 0;
    const double exact = polygonIrradiance(v, glm::dvec3(0.0), n);
    const double b1 = bruteForce(v, glm::dvec3(0.0), n, 1000), b2 = bruteForce(v, glm::dvec3(0.0), n, 2000);
    CAPTURE(c);
    CAPTURE(up);
    if (up == 0) CHECK(exact == 0.0);
    worst = std::max(worst, std::abs(exact - b2) / std::max(exact, 1e-3));
    bound = std::max(bound, std::abs(b1 - b2) / std::max(exact, 1e-3));
  }
  MESSAGE("edge formula against brute force (2000 x 8000 directions): worst relative " << worst
                                                                                       << ", the brute force's own (1000 against 2000) "
                                                                                       << bound);
  CHECK(straddling >= 6);
  CHECK(below >= 1);
  CHECK(worst < 2.0 * bound + 1e-6);
  CHECK(worst < 1e-3);
}

TEST_CASE("light kind polygon: the lit side - two-sided lights - and the reference integration to 1e-6") {
  // Lit on the side (v1 - v0) x (v2 - v0) points to: counter-clockwise seen from below faces down.
  const Light down = polygonLight({{-0.4f, 1.0f, -0.4f}, {0.4f, 1.0f, -0.4f}, {0.4f, 1.0f, 0.4f}, {-0.4f, 1.0f, 0.4f}});
  CHECK(glm::dot(down.direction, glm::vec3(0, -1, 0)) > 0.999f);
  const auto& spec = lightKindSpec(LightKind::Polygon);
  const glm::dvec3 below(0.1, 0.0, 0.0), above(0.1, 2.0, 0.0);
  CHECK(spec.exactIrradiance(down, below, {0, 1, 0}) > 0.1);
  CHECK(spec.exactIrradiance(down, above, {0, -1, 0}) == 0.0);  // its back: one-sided
  Light both = down;
  both.twoSided = true;
  CHECK(std::abs(spec.exactIrradiance(both, above, {0, -1, 0}) - spec.exactIrradiance(down, below, {0, 1, 0})) < 1e-12);
  // The reference (area quadrature about the nearest point) against the edge formula, near and far,
  // straddling: the 1e-6 the techniques' references rely on.
  const GaussLegendre rule(48);
  double worst = 0.0;
  for (const glm::dvec3& p : {glm::dvec3(0.0, 0.999, 0.0), glm::dvec3(0.39, 0.99, 0.0), glm::dvec3(1.5, 0.5, 0.2), glm::dvec3(0.0, -3.0, 0.0)})
    for (const glm::dvec3& n0 : {glm::dvec3(0, 1, 0), glm::dvec3(1, 0.2, 0), glm::dvec3(-1, 0.05, 0.3), glm::dvec3(0.3, 1, -0.2)}) {
      const glm::dvec3 n = glm::normalize(n0);
      const double e = spec.exactIrradiance(down, p, n), r = spec.integrate(down, p, n, rule, clampedCosine, &n).x;
      worst = std::max(worst, std::abs(e - r) / std::max(e, 1e-3));
    }
  MESSAGE("polygon reference against the edge formula: worst relative " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("light kind polygon: shapes the formula cannot take are config errors naming the light") {
  const std::string head = "[[lights]]\nkind = \"polygon\"\nradiance = 2\n";
  const std::string bent = configError(head + "vertices = [[0,2,0], [0,2,1], [1,2,1], [1,2.5,0]]\n");
  CHECK(bent.find("lights[0]") != std::string::npos);
  CHECK(bent.find("not planar") != std::string::npos);
  const std::string dart = configError(head + "vertices = [[0,2,0], [0,2,1], [0.2,2,0.2], [1,2,0]]\n");
  CHECK(dart.find("counter-clockwise round a convex polygon") != std::string::npos);
  const std::string line = configError(head + "vertices = [[0,2,0], [0,2,1], [0,2,2]]\n");
  CHECK(line.find("degenerate") != std::string::npos);
  const std::string two = configError(head + "vertices = [[0,2,0], [0,2,1]]\n");
  CHECK(two.find("vertices") != std::string::npos);
  const std::string nine = configError(head + "vertices = [[0,2,0],[0,2,1],[1,2,1],[1,2,0],[0,2,0],[0,2,1],[1,2,1],[1,2,0],[0,2,0]]\n");
  CHECK(nine.find("vertices") != std::string::npos);
  const std::string skew = configError("[[lights]]\nkind = \"rect\"\nradiance = 2\nposition = [0,2,0]\nhalf_u = [1,0,0]\nhalf_v = [0.5,0,1]\n");
  CHECK(skew.find("perpendicular") != std::string::npos);
  // A polygon given clockwise seen from below faces up: valid, lit upwards (the config's choice).
  CHECK(configError(head + "vertices = [[0,2,0], [0,2,1], [1,2,1], [1,2,0]]\n") == "");
}
