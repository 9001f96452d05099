// sh-basis (src/inspect/sh_basis.cpp): its signed value against the slow SH reference in
// src/sh/sh.h at every degree to 32 and every order, the complex parts, the zonal option and the
// automatic colour range. GL against the twin: tests/test_pixel_diff.cpp.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "helpers.h"
#include "sh/sh.h"
#include "technique/registry.h"
#include "core/conventions.h"

using namespace shadelab;

namespace {

// Y through the registry's value twin (what `eval` prints).
CpuShader valueOf(int l, int m, int part, bool zonal, const Environment& env, Precomputed& pre, ParamValues& p) {
  const Technique& t = findTechnique("sh-basis");
  p = ParamValues(t.params);
  p.set("l", l);
  p.set("m", m);
  p.set("part", part);
  p.set("zonal", zonal);
  pre = t.precompute(env, p);
  return t.value(ShadeInputs{p, pre, env});
}

const Environment& anyEnv() {
  static const Environment env = loadEnvironment(test::mediaPath("world/studio.exr"), 0.0f, 0.0f);
  return env;
}

std::vector<glm::vec3> dirs(int n) {
  std::mt19937 rng(7);
  std::normal_distribution<float> g;
  std::vector<glm::vec3> d{{0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {0, 0, 1}};
  while (int(d.size()) < n) {
    const glm::vec3 v(g(rng), g(rng), g(rng));
    if (glm::length(v) > 1e-3f) d.push_back(glm::normalize(v));
  }
  return d;
}

}  // namespace

// Float recurrence against std::assoc_legendre in double: the error is relative to the
// function's own peak (a colour map shows Y / max |Y|): float rounding grows with l (measured
// 2.4e-5 over l <= 32; 8-bit colour steps are 4e-3).
constexpr double kBasisTolerance = 5e-5;

TEST_CASE("sh-basis: real Y_l^m matches the slow reference for every l to 32 and every m") {
  const std::vector<glm::vec3> ds = dirs(300);
  double worst = 0, worst20 = 0;
  for (int l = 0; l <= 32; ++l)
    for (int m = -l; m <= l; ++m) {
      Precomputed pre;
      ParamValues p;
      const CpuShader y = valueOf(l, m, 0, false, anyEnv(), pre, p);
      const double peak = pre.floats.at("u_shMax");
      for (const glm::vec3& d : ds) {
        Surface s{};
        s.normal = d;
        const double err = std::abs(double(y(s).x) - sh::basisReference(l, m, glm::dvec3(d))) / peak;
        worst = std::max(worst, err);
        if (l <= 20) worst20 = std::max(worst20, err);
      }
    }
  MESSAGE("worst |Y - reference| / max |Y|: " << worst << " (l <= 20: " << worst20 << ")");
  CHECK(worst < kBasisTolerance);
  CHECK(worst20 < kBasisTolerance);
}

TEST_CASE("sh-basis: complex parts and zonal option") {
  const std::vector<glm::vec3> ds = dirs(100);
  for (const int m : {-15, -3, 1, 10, 20}) {
    Precomputed p1, p2, p3;
    ParamValues v1, v2, v3;
    const CpuShader re = valueOf(20, m, 1, false, anyEnv(), p1, v1);
    const CpuShader im = valueOf(20, m, 2, false, anyEnv(), p2, v2);
    const CpuShader zonal = valueOf(20, m, 0, true, anyEnv(), p3, v3);
    const int am = std::abs(m);
    for (const glm::vec3& d : ds) {
      Surface s{};
      s.normal = d;
      // Re K P e^(i m phi) = K P cos(m phi) = Y_l^|m| / sqrt2; Im = sign(m) Y_l^-|m| / sqrt2.
      CHECK(re(s).x == doctest::Approx(sh::basisReference(20, am, d) / std::sqrt(2.0)).epsilon(1e-4).scale(1.0));
      CHECK(im(s).x == doctest::Approx((m < 0 ? -1 : 1) * sh::basisReference(20, -am, d) / std::sqrt(2.0)).epsilon(1e-4).scale(1.0));
      CHECK(zonal(s).x == doctest::Approx(sh::basisReference(20, 0, d)).epsilon(1e-4).scale(1.0));
    }
  }
  // |m| > l is 0 everywhere (and the range stays finite).
  Precomputed pre;
  ParamValues p;
  Surface s{};
  s.normal = {0.3f, 0.4f, 0.5f};
  CHECK(valueOf(3, 5, 0, false, anyEnv(), pre, p)(s).x == 0.0f);
  CHECK(pre.floats.at("u_shMax") == 1.0f);
}

TEST_CASE("sh-basis: the automatic colour range is max |Y| over the sphere") {
  // Y_1^0 = sqrt(3/4pi) cos theta peaks at the pole; Y_20^20 on the equator, sqrt2 K (2l-1)!!.
  Precomputed pre;
  ParamValues p;
  valueOf(1, 0, 0, false, anyEnv(), pre, p);
  CHECK(pre.floats.at("u_shMax") == doctest::Approx(std::sqrt(3.0 / (4.0 * conv::kPiD))).epsilon(1e-6));
  const CpuShader y = valueOf(20, 20, 0, false, anyEnv(), pre, p);
  Surface s{};
  s.normal = {0, 0, 1};  // lab +Z = SH x: on the equator, phi = 0
  CHECK(pre.floats.at("u_shMax") == doctest::Approx(std::abs(y(s).x)).epsilon(1e-5));
  // The colour map's ends: +max red, -max blue, 0 white.
  const Technique& t = findTechnique("sh-basis");
  const glm::vec3 red = t.cpu(ShadeInputs{p, pre, anyEnv()})(s);
  CHECK(red.r > 5 * red.b);
}
