// Spherical harmonics (src/sh/sh.h): the fast basis against a slow reference, orthonormality,
// projection against least squares, the clamped-cosine coefficients, rotation invariance of
// the power spectrum, windowing.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.h"
#include "mapping/equirect.h"
#include "scene/environment.h"
#include "core/texture.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/least_squares.h"
#include "sh/ringing_window.h"
#include "core/conventions.h"

using namespace shadelab;

namespace {

std::vector<glm::vec3> randomDirs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  std::vector<glm::vec3> d;
  while (int(d.size()) < n) {
    const glm::vec3 v(g(rng), g(rng), g(rng));
    if (glm::length(v) > 1e-3f) d.push_back(glm::normalize(v));
  }
  return d;
}

// A smooth, band-unlimited test radiance: two coloured lobes.
glm::vec3 lobes(glm::vec3 d) {
  const float a = std::exp(6.0f * (glm::dot(d, glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f))) - 1.0f));
  const float b = std::exp(3.0f * (glm::dot(d, glm::normalize(glm::vec3(-0.7f, -0.2f, 0.4f))) - 1.0f));
  return glm::vec3(2.0f * a + 0.1f, a + 0.5f * b + 0.1f, b + 0.1f);
}

}  // namespace

TEST_CASE("sh: the fast recurrence matches the slow reference basis to order 16") {
  const int order = 16;
  std::vector<float> fast(sh::coeffCount(order));
  double worst = 0;
  for (glm::vec3 d : randomDirs(300, 1)) {
    sh::evalBasis(order, d, fast.data());
    for (int l = 0; l < order; ++l)
      for (int m = -l; m <= l; ++m) worst = std::max(worst, std::abs(fast[sh::index(l, m)] - sh::basisReference(l, m, d)));
  }
  // float recurrence over 16 bands; basis values reach ~1.1 here.
  CHECK(worst < 2e-5);
}

TEST_CASE("sh: the named convention: R&H 2001 band 0-2 constants - no Condon-Shortley phase - SH z = lab up") {
  // SH axes (x, y, z) = lab (z, x, y).
  const glm::vec3 lx(1, 0, 0), ly(0, 1, 0), lz(0, 0, 1);
  CHECK(sh::basisReference(0, 0, ly) == doctest::Approx(0.282095).epsilon(1e-6));
  CHECK(sh::basisReference(1, -1, lx) == doctest::Approx(0.488603).epsilon(1e-6));  // y_sh = lab x
  CHECK(sh::basisReference(1, 0, ly) == doctest::Approx(0.488603).epsilon(1e-6));   // z_sh = lab y
  CHECK(sh::basisReference(1, 1, lz) == doctest::Approx(0.488603).epsilon(1e-6));   // x_sh = lab z, positive: no (-1)^m
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.5, -0.8));
  const glm::dvec3 s = sh::toShAxes(d);
  CHECK(sh::basisReference(2, -2, d) == doctest::Approx(1.092548 * s.x * s.y).epsilon(1e-5));
  CHECK(sh::basisReference(2, -1, d) == doctest::Approx(1.092548 * s.y * s.z).epsilon(1e-5));
  CHECK(sh::basisReference(2, 1, d) == doctest::Approx(1.092548 * s.x * s.z).epsilon(1e-5));
  CHECK(sh::basisReference(2, 0, d) == doctest::Approx(0.315392 * (3 * s.z * s.z - 1)).epsilon(1e-5));
  CHECK(sh::basisReference(2, 2, d) == doctest::Approx(0.546274 * (s.x * s.x - s.y * s.y)).epsilon(1e-5));
}

TEST_CASE("sh: orthonormal under solid-angle quadrature (order 8 - 512x256 texels)") {
  const int order = 8, k = sh::coeffCount(order), h = 256, w = 512;
  std::vector<double> gram(size_t(k) * k, 0.0);
  std::vector<float> y(k);
  for (int j = 0; j < h; ++j) {
    const double dw = mapping::equirectTexelSolidAngle(j, w, h);
    for (int i = 0; i < w; ++i) {
      sh::evalBasis(order, mapping::equirectUvToDir({(i + 0.5f) / w, (j + 0.5f) / h}), y.data());
      for (int a = 0; a < k; ++a)
        for (int b = 0; b <= a; ++b) gram[size_t(a) * k + b] += dw * y[a] * y[b];
    }
  }
  double worst = 0;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b <= a; ++b) worst = std::max(worst, std::abs(gram[size_t(a) * k + b] - (a == b ? 1.0 : 0.0)));
  CHECK(worst < 2e-3);  // midpoint rule, error ~ (l pi / h)^2 / 24 for l = 7
}

TEST_CASE("sh: white furnace: L00 = 2 sqrt(pi) L - every other coefficient 0 - irradiance pi L") {
  const float L = 0.75f;
  const sh::Coeffs c = sh::project(Image(512, 256, glm::vec3(L)), 8);
  CHECK(c[0].x == doctest::Approx(2 * std::sqrt(conv::kPiD) * L).epsilon(1e-6));
  // midpoint rule on 256 rows: ~(l pi / h)^2 / 24 of L00 for the zonal terms up to l = 7
  for (size_t i = 1; i < c.size(); ++i) CHECK(glm::length(c[i]) < 3e-4);
  const sh::Coeffs e = sh::irradianceCoeffs(c, sh::Window::Hann);
  for (glm::vec3 d : randomDirs(50, 2)) CHECK(sh::evaluate(e, d).y == doctest::Approx(conv::kPiD * L).epsilon(2e-4));
}

TEST_CASE("sh: the separable projection equals the per-texel reference projection") {
  const Image img = test::latlong(64, lobes);
  const glm::mat3 rot = glm::mat3(glm::rotate(glm::mat4(1.0f), 0.7f, glm::vec3(0, 1, 0)));
  const sh::Coeffs fast = sh::project(img, 6, rot), slow = sh::projectReference(img, 6, rot);
  for (size_t i = 0; i < fast.size(); ++i) CHECK(glm::length(fast[i] - slow[i]) < 1e-5);
}

TEST_CASE("sh: projection and least squares agree - both recover a band-limited function") {
  // A function of order 4 exactly: both fits must return its coefficients.
  const int order = 4;
  sh::Coeffs truth(sh::coeffCount(order));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& c : truth) c = glm::dvec3(u(rng), u(rng), u(rng));
  auto f = [&](glm::vec3 d) { return glm::vec3(sh::evaluate(truth, d)); };
  const sh::Coeffs projected = sh::project(test::latlong(256, f), order);
  const std::vector<glm::vec3> dirs = randomDirs(400, 6);
  std::vector<glm::vec3> values;
  for (glm::vec3 d : dirs) values.push_back(f(d));
  const sh::Coeffs fitted = sh::fitLeastSquares(dirs, values, std::vector<double>(dirs.size(), 1.0), order);
  for (size_t i = 0; i < truth.size(); ++i) {
    CHECK(glm::length(projected[i] - truth[i]) < 2e-4);  // quadrature error
    CHECK(glm::length(fitted[i] - truth[i]) < 1e-5);     // exact up to float basis values
  }
  // On a real map (not band-limited) the solid-angle-weighted fit over texel centres is the
  // projection up to the quadrature's departure from orthonormality.
  const Image city = boxResize(readImage(test::mediaPath("world/city.exr")), 256, 128);
  std::vector<glm::vec3> cd, cv;
  std::vector<double> cw;
  for (int j = 0; j < city.height; ++j)
    for (int i = 0; i < city.width; ++i) {
      cd.push_back(mapping::equirectUvToDir({(i + 0.5f) / city.width, (j + 0.5f) / city.height}));
      cv.push_back(city.at(i, j));
      cw.push_back(mapping::equirectTexelSolidAngle(j, city.width, city.height));
    }
  const sh::Coeffs p = sh::project(city, 3), q = sh::fitLeastSquares(cd, cv, cw, 3);
  for (size_t i = 0; i < p.size(); ++i) CHECK(glm::length(p[i] - q[i]) < 1e-3 * glm::length(p[0]));
  CHECK(test::errorOf([&] { sh::fitLeastSquares({cd[0], cd[1]}, {cv[0], cv[1]}, {1.0, 1.0}, 3); })
            .find("do not determine") != std::string::npos);
}

TEST_CASE("sh: clamped-cosine A_l (R&H 2001) against numerical integration - and the n^T M n form") {
  CHECK(sh::clampedCosineA(0) == doctest::Approx(conv::kPiD));
  CHECK(sh::clampedCosineA(1) == doctest::Approx(2 * conv::kPiD / 3));
  CHECK(sh::clampedCosineA(2) == doctest::Approx(conv::kPiD / 4));
  CHECK(sh::clampedCosineA(3) == 0.0);
  CHECK(sh::clampedCosineA(4) == doctest::Approx(-conv::kPiD / 24));
  // A_l = 2 pi int_0^1 P_l(t) t dt, by midpoint rule with std::legendre.
  for (int l = 0; l <= 12; ++l) {
    double s = 0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      s += std::legendre(l, t) * t / n;
    }
    CHECK(sh::clampedCosineA(l) == doctest::Approx(2 * conv::kPiD * s).epsilon(1e-6));
  }
  // The quadratic form equals the order-3 sum with A_l.
  const sh::Coeffs c = sh::project(test::latlong(64, lobes), 3);
  const std::vector<glm::vec3> m = sh::rhMatrix(c);
  const sh::Coeffs e = sh::irradianceCoeffs(c, sh::Window::None);
  for (glm::vec3 d : randomDirs(50, 7))
    CHECK(glm::length(glm::dvec3(sh::rhIrradiance(m, sh::toShAxes(d))) - sh::evaluate(e, d)) < 1e-5 * glm::length(e[0]) * 10);
}

TEST_CASE("sh: rotating the environment changes the coefficients - not the power spectrum") {
  const int order = 6;
  const glm::mat3 r = glm::mat3(glm::rotate(glm::mat4(1.0f), 1.1f, glm::normalize(glm::vec3(1, 0.5f, -0.3f))));
  const sh::Coeffs a = sh::project(test::latlong(256, lobes), order);
  const sh::Coeffs b = sh::project(test::latlong(256, [&](glm::vec3 d) { return lobes(r * d); }), order);
  const auto pa = sh::powerSpectrum(a), pb = sh::powerSpectrum(b);
  double changed = 0;
  for (size_t i = 1; i < a.size(); ++i) changed = std::max(changed, glm::length(a[i] - b[i]));
  CHECK(changed > 0.05);
  for (int l = 0; l < order; ++l) {
    CAPTURE(l);
    CHECK(glm::length(pa[l] - pb[l]) < 2e-4 * glm::length(pa[0]));
  }
}

TEST_CASE("sh: windows (Sloan 2008) keep band 0 and taper the rest - names parse") {
  for (sh::Window w : {sh::Window::None, sh::Window::Hann, sh::Window::Lanczos}) {
    CHECK(sh::windowFactor(w, 0, 3) == 1.0);
    CHECK(sh::parseWindow(sh::windowName(w)) == w);
  }
  CHECK(sh::windowFactor(sh::Window::Hann, 1, 3) == doctest::Approx(0.75));
  CHECK(sh::windowFactor(sh::Window::Hann, 2, 3) == doctest::Approx(0.25));
  CHECK(sh::windowFactor(sh::Window::Lanczos, 1, 3) == doctest::Approx(std::sin(conv::kPiD / 3) / (conv::kPiD / 3)));
  CHECK(test::errorOf([] { sh::parseWindow("hamming"); }).find("known: none, hann, lanczos") != std::string::npos);
}
