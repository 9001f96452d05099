// SH rotation matrices (src/sh/rotation.h), in the spirit of google/spherical-harmonics' tests
// but tighter and to order 64: each band orthogonal, composition, the closed form about the
// pole, band 1 = the 3x3 rotation, rotate-then-evaluate = evaluate at the turned direction, and
// rotate = reproject the turned environment. Each check prints its worst figure at orders 4,
// 16 and 64 (SHADELAB_TEST_PRINT_ROTATION=1) for the closing note.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "helpers.h"
#include "mapping/equirect.h"
#include "scene/environment.h"
#include "sh/rotation.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/ringing_window.h"

using namespace shadelab;

namespace {

bool printFigures() {
  const char* e = std::getenv("SHADELAB_TEST_PRINT_ROTATION");
  return e && *e && std::string(e) != "0";
}

glm::dmat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  glm::dvec3 axis(g(rng), g(rng), g(rng));
  return sh::axisAngle(axis, std::uniform_real_distribution<double>(-3.1, 3.1)(rng));
}

sh::Coeffs randomCoeffs(int order, std::mt19937& rng) {
  std::normal_distribution<double> g;
  sh::Coeffs c(sh::coeffCount(order));
  for (auto& v : c) v = glm::dvec3(g(rng), g(rng), g(rng));
  return c;
}

double maxDiff(const sh::Coeffs& a, const sh::Coeffs& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(a[i][c] - b[i][c]));
  return m;
}
double maxAbs(const sh::Coeffs& a) {
  double m = 0;
  for (const auto& v : a)
    for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(v[c]));
  return m;
}

constexpr int kOrders[] = {4, 16, 64};

}  // namespace

TEST_CASE("sh rotation: every band's matrix is orthogonal (D D^T = I) to order 64 within 1e-12") {
  std::mt19937 rng(11);
  for (int order : kOrders) {
    double worst = 0;
    for (int trial = 0; trial < 3; ++trial) {
      const sh::Rotation r(randomRotation(rng), order);
      for (int l = 0; l < order; ++l)
        for (int a = -l; a <= l; ++a)
          for (int b = -l; b <= l; ++b) {
            double s = 0;
            for (int k = -l; k <= l; ++k) s += r.at(l, a, k) * r.at(l, b, k);
            worst = std::max(worst, std::abs(s - (a == b ? 1.0 : 0.0)));
          }
    }
    CAPTURE(order);
    CHECK(worst < 1e-12);
    if (printFigures()) MESSAGE("orthogonality, order " << order << ": max |D D^T - I| = " << worst);
  }
}

TEST_CASE("sh rotation: band 1 is the 3x3 rotation - band 0 is 1") {
  std::mt19937 rng(5);
  const glm::dmat3 m = randomRotation(rng);
  const sh::Rotation r(m, 2);
  CHECK(r.at(0, 0, 0) == 1.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(r.at(1, i - 1, j - 1) == doctest::Approx(m[j][i]).epsilon(1e-15));
}

TEST_CASE("sh rotation: composition D(R1 R2) = D(R1) D(R2) to order 64") {
  std::mt19937 rng(3);
  for (int order : kOrders) {
    const glm::dmat3 a = randomRotation(rng), b = randomRotation(rng);
    const sh::Coeffs c = randomCoeffs(order, rng);
    const sh::Coeffs once = sh::Rotation(a * b, order).apply(c);
    const sh::Coeffs twice = sh::Rotation(a, order).apply(sh::Rotation(b, order).apply(c));
    const double worst = maxDiff(once, twice) / maxAbs(c);
    CAPTURE(order);
    CHECK(worst < 1e-12);
    if (printFigures()) MESSAGE("composition, order " << order << ": max |D(AB)c - D(A)D(B)c| / max|c| = " << worst);
  }
}

TEST_CASE("sh rotation: about the pole (lab +Y) the recurrence equals the closed form") {
  std::mt19937 rng(7);
  for (int order : kOrders) {
    const sh::Coeffs c = randomCoeffs(order, rng);
    double worst = 0;
    for (double angle : {0.3, -1.7, 2.9}) {
      const sh::Coeffs a = sh::Rotation(sh::axisAngle({0, 1, 0}, angle), order).apply(c);
      worst = std::max(worst, maxDiff(a, sh::rotateAboutPole(c, angle)) / maxAbs(c));
    }
    CAPTURE(order);
    CHECK(worst < 1e-12);
    if (printFigures()) MESSAGE("closed form about the pole, order " << order << ": max difference / max|c| = " << worst);
  }
}

TEST_CASE("sh rotation: rotate then evaluate = evaluate at the turned-back direction (f'(d) = f(R^T d))") {
  std::mt19937 rng(13);
  std::normal_distribution<double> g;
  for (int order : kOrders) {
    const glm::dmat3 m = randomRotation(rng);
    const sh::Coeffs c = randomCoeffs(order, rng);
    const sh::Coeffs rc = sh::Rotation(m, order).apply(c);
    double worst = 0, scale = 0;
    for (int k = 0; k < 64; ++k) {
      const glm::dvec3 d = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
      const glm::dvec3 a = sh::evaluate(rc, d), b = sh::evaluate(c, glm::transpose(m) * d);
      worst = std::max(worst, glm::length(a - b));
      scale = std::max(scale, glm::length(b));
    }
    CAPTURE(order);
    CHECK(worst < 1e-12 * scale);
    if (printFigures()) MESSAGE("rotate-then-evaluate, order " << order << ": max |f'(d) - f(R^T d)| / max|f| = " << worst / scale);
  }
}

TEST_CASE("sh rotation: rotating the coefficients = reprojecting the turned environment (any axis)") {
  // A small map (the reprojection is order^2 a texel): the same quadrature points turned, so the
  // two agree to rounding whatever the map's own quadrature error.
  Image img(64, 32);
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) {
      const glm::vec3 d = mapping::equirectUvToDir({(i + 0.5f) / 64, (j + 0.5f) / 32});
      img.at(i, j) = glm::vec3(1.0f + d.x, 0.5f + std::max(d.y, 0.0f) * 4.0f, (i * 7 + j * 3) % 5 * 0.25f);
    }
  const glm::dmat3 m = sh::axisAngle({0.3, -0.8, 0.5}, 1.234);
  for (int order : kOrders) {
    const sh::Coeffs base = sh::projectRotated(img, order, glm::dmat3(1.0));
    const sh::Coeffs turned = sh::projectRotated(img, order, m);
    const double worst = maxDiff(sh::Rotation(m, order).apply(base), turned) / maxAbs(base);
    CAPTURE(order);
    CHECK(worst < 1e-12);
    if (printFigures()) MESSAGE("rotate vs reproject, order " << order << ": max difference / max|c| = " << worst);
  }
  // The lab's separable projection about the pole: sh::project with the map turned about +Y.
  const sh::Coeffs c0 = sh::project(img, 16, glm::mat3(1.0f), sh::Azimuthal::DirectDouble);
  const glm::dmat3 turn = sh::axisAngle({0, 1, 0}, 0.7);
  const sh::Coeffs c1 = sh::project(img, 16, glm::mat3(turn), sh::Azimuthal::DirectDouble);
  CHECK(maxDiff(sh::Rotation(turn, 16).apply(c0), c1) / maxAbs(c0) < 1e-6);  // the map's turn is a float matrix
}

TEST_CASE("sh rotation: refuses a matrix that is no rotation - an order out of range - a zero axis") {
  CHECK(test::errorOf([] { sh::Rotation(glm::dmat3(2.0), 4); }).find("not a rotation") != std::string::npos);
  CHECK(test::errorOf([] { sh::Rotation(glm::dmat3(1.0) * (1 + 1e-4), 4); }).find("not a rotation") != std::string::npos);
  CHECK(test::errorOf([] { sh::Rotation(glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)), 4); })
            .find("not a rotation") != std::string::npos);
  CHECK(test::errorOf([] { sh::Rotation(glm::dmat3(1.0), 65); }).find("out of range") != std::string::npos);
  CHECK(test::errorOf([] { sh::axisAngle({0, 0, 0}, 1.0); }).find("non-zero") != std::string::npos);
  CHECK(test::errorOf([] { sh::Rotation(glm::dmat3(1.0), 4).apply(sh::Coeffs(25)); }).find("applied to order 5") != std::string::npos);
}

TEST_CASE("environment.rotation_axis: a map turned about any axis - SH through rotation matrices - the techniques follow it") {
  const Environment flat = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  const Environment turned = loadEnvironment(test::mediaPath("world/city.exr"), 40, 0, {1, 0, 0.5f});
  // sh::project of the turned map: the unturned projection rotated (the pole moves, so the
  // separable sums cannot take the turn themselves).
  const sh::Coeffs a = sh::project(turned.map.levels[0], 8, glm::transpose(turned.envFromWorld));
  const sh::Coeffs b = sh::Rotation(glm::dmat3(glm::transpose(turned.envFromWorld)), 8).apply(sh::project(flat.map.levels[0], 8));
  CHECK(maxDiff(a, b) < 1e-12 * maxAbs(b));
  // The world sees the turn: the SH irradiance at n of the turned map is the flat map's at R^T n.
  const sh::Coeffs e = sh::irradianceCoeffs(a, sh::Window::None), e0 = sh::irradianceCoeffs(sh::project(flat.map.levels[0], 8), sh::Window::None);
  const glm::dmat3 r = glm::transpose(glm::dmat3(turned.envFromWorld));
  for (glm::dvec3 n : {glm::dvec3(0, 1, 0), glm::dvec3(0.6, -0.2, 0.77), glm::dvec3(-1, 0, 0)}) {
    n = glm::normalize(n);
    // The map's turn is a float matrix (Rotation makes it orthonormal in double): 1e-7.
    CHECK(glm::length(sh::evaluate(e, n) - sh::evaluate(e0, glm::transpose(r) * n)) < 1e-6 * glm::length(sh::evaluate(e0, glm::transpose(r) * n)));
  }
  CHECK(test::errorOf([] { loadEnvironment(test::mediaPath("world/city.exr"), 10, 0, {0, 0, 0}); }).find("rotation axis") != std::string::npos);
}
