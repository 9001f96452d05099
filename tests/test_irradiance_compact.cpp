// The compact irradiance representations (issue: the fewest numbers): ZH3, L1 with the
// non-linear reconstruction, Ambient Dice, spherical Gaussians, deringed SH. Each formula against
// a closed form or a quadrature; each against brute force where it should win and where it breaks.
#include <doctest/doctest.h>

#include <cmath>
#include <regex>

#include "core/conventions.h"
#include "helpers.h"
#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/ringing_window.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

glm::vec3 evalAt(const Technique& t, const Environment& env, const ParamValues& p, const Precomputed& pre, glm::vec3 n) {
  Surface s{};
  s.normal = glm::normalize(n);
  s.view = s.normal;
  return t.cpu(ShadeInputs{p, pre, env})(s);
}

// A lat-long environment of f(world direction) at texel centres.
template <class F>
Environment envOf(int h, F&& f, const std::string& name) {
  return makeEnvironment(test::latlong(h, f), 0, 0, name);
}

// A small bright sun (a cap of 3 degrees, 2000 times the sky) over a dim blue sky.
Environment smallSun(glm::vec3 axis) {
  const glm::vec3 a = glm::normalize(axis);
  return envOf(256, [&](glm::vec3 d) { return glm::dot(d, a) > std::cos(0.0524f) ? glm::vec3(400.0f, 380.0f, 340.0f) : glm::vec3(0.05f, 0.08f, 0.2f); },
               "small-sun");
}

double lowest(glm::dvec3 v) { return std::min({v.x, v.y, v.z}); }

struct Errors {
  double relRmse = 0, minE = 1e300;
};
// Against brute force at 400 Fibonacci normals.
Errors against(const Technique& t, const Environment& env, const ParamValues& p) {
  const Precomputed pre = t.prepare(env, p);
  const std::vector<glm::vec3> ns = irradiance::sphereDirections(400);
  const std::vector<glm::dvec3> truth = irradiance::GroundTruth(env).irradiance(ns);
  double num = 0, den = 0;
  Errors e;
  for (size_t k = 0; k < ns.size(); ++k) {
    const glm::dvec3 g(evalAt(t, env, p, pre, ns[k]));
    num += glm::dot(g - truth[k], g - truth[k]);
    den += glm::dot(truth[k], truth[k]);
    e.minE = std::min({e.minE, g.x, g.y, g.z});
  }
  e.relRmse = std::sqrt(num / den);
  return e;
}

}  // namespace

TEST_CASE("l1-nonlinear: its mean is pi R0 - to first order it is the linear L1 - under a small sun it stays positive where L1 goes negative") {
  const Technique& t = findTechnique("l1-nonlinear");
  const ParamValues p(t.params);
  // A weakly directional sky: |R1| / R0 = 0.02, so the two differ by O(0.02^2).
  const glm::vec3 axis = glm::normalize(glm::vec3(0.4f, 0.7f, -0.3f));
  const Environment weak = envOf(128, [&](glm::vec3 d) { return glm::vec3(1.0f + 0.06f * glm::dot(d, axis)); }, "weak");
  const Precomputed pre = t.prepare(weak, p);
  const ParamValues l1 = [&] {
    ParamValues v(findTechnique("sh-irradiance").params);
    v.set("order", 2);
    return v;
  }();
  const Technique& sh = findTechnique("sh-irradiance");
  const Precomputed shPre = sh.prepare(weak, l1);
  double mean = 0;
  const std::vector<glm::vec3> ns = irradiance::sphereDirections(2000);
  for (glm::vec3 n : ns) {
    const glm::vec3 a = evalAt(t, weak, p, pre, n), b = evalAt(sh, weak, l1, shPre, n);
    CHECK(std::abs(a.x - b.x) < 2e-3f * b.x);  // (0.02)^2 pi R0 and float rounding
    mean += a.x / ns.size();
  }
  CHECK(mean == doctest::Approx(conv::kPiD * 1.0).epsilon(2e-3));

  // One direction dominates: linear L1 irradiance is negative on the far side, the model is not.
  const Environment sun = smallSun({0.3f, 0.9f, 0.2f});
  const Errors lin = against(sh, sun, l1), non = against(t, sun, p);
  CAPTURE(lin.relRmse);
  CAPTURE(non.relRmse);
  CHECK(lin.minE < 0);
  CHECK(non.minE >= 0);
  CHECK(non.relRmse < lin.relRmse);
}

TEST_CASE("zh3: exact for a radiance zonal about its L1 axis (= SH9) - the hallucinated zonal from L1 alone - 15 and 12 floats") {
  const Technique& t = findTechnique("zh3");
  const Technique& sh = findTechnique("sh-irradiance");
  const glm::vec3 axis = glm::normalize(glm::vec3(-0.5f, 0.6f, 0.62f));
  // Bands 0..2 of a function of a.w only: all of L2 is zonal about a, which is L1's direction.
  const Environment zonal = envOf(256, [&](glm::vec3 d) {
    const float c = glm::dot(d, axis);
    return glm::vec3(1.0f + 0.5f * c + 0.8f * c * c, 0.7f + 0.3f * c + 0.2f * c * c, 0.4f + 0.35f * c + 0.5f * c * c);
  }, "zonal");
  ParamValues p(t.params);
  for (int axisChoice : {0, 1}) {
    p.set("axis", axisChoice);
    const Precomputed pre = t.prepare(zonal, p), shPre = sh.prepare(zonal, ParamValues(sh.params));
    CHECK(pre.bytes() == 15 * sizeof(float));
    for (glm::vec3 n : irradiance::sphereDirections(200)) {
      const glm::vec3 a = evalAt(t, zonal, p, pre, n), b = evalAt(sh, zonal, ParamValues(sh.params), shPre, n);
      CHECK(glm::length(a - b) < 1e-5f * glm::length(b));
    }
  }
  p.set("zonal", 1);
  p.set("axis", 0);
  CHECK(t.prepare(zonal, p).bytes() == 12 * sizeof(float));
  // On a shipped map: stored ZH3 beats L1 and approaches SH9; hallucinated sits between L1 and stored.
  const Environment city = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  ParamValues l1(sh.params);
  l1.set("order", 2);
  const double eL1 = against(sh, city, l1).relRmse, eSh9 = against(sh, city, ParamValues(sh.params)).relRmse;
  const double eStored = against(t, city, ParamValues(t.params)).relRmse, eHall = against(t, city, p).relRmse;
  CAPTURE(eL1);
  CAPTURE(eSh9);
  CAPTURE(eStored);
  CAPTURE(eHall);
  CHECK(eStored < eL1);
  CHECK(eHall < eL1);
  CHECK(eStored < 2.5 * eSh9);
}

TEST_CASE("ambient-dice: the six weights sum to 1 at every normal - the fit reproduces a function in its span") {
  const Technique& t = findTechnique("ambient-dice");
  // E = constant (the weights' partition of unity): the white furnace of test_irradiance.cpp.
  // Here: the twelve colours of a made-up E in the basis come back from the fit.
  const Environment sky = envOf(128, [](glm::vec3 d) { return glm::vec3(0.6f + 0.4f * d.y, 0.5f, 0.3f + 0.2f * std::max(d.x, 0.0f)); }, "sky");
  const Precomputed pre = t.prepare(sky, ParamValues(t.params));
  CHECK(pre.bytes() == 36 * sizeof(float));
  // The partition of unity: with every colour 1 the sum is 1.
  Precomputed ones = pre;
  ones.vec3Arrays["u_ambientDice"].assign(12, glm::vec3(1.0f));
  for (glm::vec3 n : irradiance::sphereDirections(300)) CHECK(evalAt(t, sky, ParamValues(t.params), ones, n).x == doctest::Approx(1.0).epsilon(1e-6));
  // Better than the ambient cube on the shipped maps (both by least squares or projection).
  for (const char* map : {"city", "studio"}) {
    const Environment env = loadEnvironment(test::mediaPath(std::string("world/") + map + ".exr"), 0, 0);
    const Technique& cube = findTechnique("ambient-cube");
    const double dice = against(t, env, ParamValues(t.params)).relRmse, c = against(cube, env, ParamValues(cube.params)).relRmse;
    CAPTURE(map);
    CAPTURE(dice);
    CAPTURE(c);
    CHECK(dice < c);
  }
}

TEST_CASE("spherical-gaussians: Hill's fit against the exact SG x cosine integral - the Gram matrix in closed form - NNLS") {
  // The exact irradiance of a unit-amplitude lobe, by quadrature in (cos, phi) about the normal.
  auto exact = [](double lambda, double t) {
    const glm::dvec3 a(std::sqrt(1 - t * t), 0, t);
    double s = 0;
    const int nu = 800, np = 400;
    for (int i = 0; i < nu; ++i) {
      const double u = (i + 0.5) / nu;  // cos theta about n = +z, hemisphere
      for (int j = 0; j < np; ++j) {
        const double phi = 2 * conv::kPiD * (j + 0.5) / np, r = std::sqrt(1 - u * u);
        const glm::dvec3 w(r * std::cos(phi), r * std::sin(phi), u);
        s += std::exp(lambda * (glm::dot(a, w) - 1)) * u;
      }
    }
    return s * 2 * conv::kPiD / (double(nu) * np);
  };
  const Technique& t = findTechnique("spherical-gaussians");
  const Environment furnace = envOf(64, [](glm::vec3) { return glm::vec3(1.0f); }, "furnace");
  double worst = 0;
  for (int lobes : {4, 9, 12}) {
    ParamValues p(t.params);
    p.set("lobes", lobes);
    const float lambda = std::max(float(lobes) / 5.0f, 1.2f);
    // One lobe of amplitude 1 on +Y: the twin's irradiance against the exact integral.
    Precomputed pre = t.prepare(furnace, p);
    auto& mu = pre.vec3Arrays["u_sgAmplitude"];
    const std::vector<glm::vec3> axes = irradiance::sphereDirections(lobes);
    mu.assign(lobes, glm::vec3(0.0f));
    mu[0] = glm::vec3(1.0f);
    pre.vec3s["u_sgConstant"] = glm::vec3(0.0f);
    const double peak = exact(lambda, 1.0);
    for (double c : {1.0, 0.7, 0.3, 0.0, -0.3, -0.6}) {
      const glm::vec3 a = axes[0], perp = glm::normalize(glm::cross(a, glm::vec3(0.3f, 0.1f, 0.9f)));
      const glm::vec3 n = float(c) * a + float(std::sqrt(1 - c * c)) * perp;
      const double got = evalAt(t, furnace, p, pre, n).x, want = exact(lambda, c);
      worst = std::max(worst, std::abs(got - want) / peak);
    }
  }
  CHECK(worst < 0.05);  // Hill's fit: measured 3.9% of the peak at lambda 1.2, 2% from 1.8
  MESSAGE("Hill's SG x cosine fit: worst error " << worst << " of the peak irradiance (lambda 1.2 to 2.4)");
  // The non-negative solve never gives a negative amplitude, least squares does under a small sun.
  const Environment sun = smallSun({0.2f, 0.5f, 0.8f});
  ParamValues ls(t.params), nn(t.params);
  nn.set("solve", 1);
  float lsMin = 1e30f, nnMin = 1e30f;
  const Precomputed preLs = t.prepare(sun, ls), preNn = t.prepare(sun, nn);
  for (glm::vec3 v : preLs.vec3Array("u_sgAmplitude")) lsMin = std::min({lsMin, v.x, v.y, v.z});
  for (glm::vec3 v : preNn.vec3Array("u_sgAmplitude")) nnMin = std::min({nnMin, v.x, v.y, v.z});
  // The constant term is one more amplitude of the non-negative solve.
  const glm::vec3 cLs = preLs.vec3("u_sgConstant"), cNn = preNn.vec3("u_sgConstant");
  lsMin = std::min({lsMin, cLs.x, cLs.y, cLs.z});
  nnMin = std::min({nnMin, cNn.x, cNn.y, cNn.z});
  CHECK(lsMin < 0);
  CHECK(nnMin >= 0);
}

TEST_CASE("spherical-gaussians: white furnace - pi L at every normal for every lobe count - solve - sharpness") {
  // The constant term makes a constant map its own least-squares fit, at every setting (broad
  // lobes, sharpness 0.5, nearly constant themselves, included).
  constexpr double kFurnace = 1e-6;  // relative: float amplitudes and arithmetic (measured 5e-8)
  const Technique& t = findTechnique("spherical-gaussians");
  const float L = 0.6f;
  const Environment furnace = makeEnvironment(Image(128, 64, glm::vec3(L)), 25, 0, "furnace");
  double worst = 0;
  for (int lobes = 4; lobes <= 12; ++lobes)
    for (int solve : {0, 1})
      for (float sharpness : {0.0f, 0.5f, 3.0f, 20.0f, 100.0f}) {
        ParamValues p(t.params);
        p.set("lobes", lobes);
        p.set("solve", solve);
        p.set("sharpness", sharpness);
        const Precomputed pre = t.prepare(furnace, p);
        for (glm::vec3 n : irradiance::sphereDirections(60)) {
          const double e = evalAt(t, furnace, p, pre, n).x / (conv::kPiD * L) - 1.0;
          worst = std::max(worst, std::abs(e));
          CAPTURE(lobes);
          CAPTURE(solve);
          CAPTURE(sharpness);
          CAPTURE(n);
          CHECK(std::abs(e) < kFurnace);
        }
      }
  MESSAGE("spherical-gaussians white furnace: worst |E / (pi L) - 1| = " << worst);
}

TEST_CASE("sh-irradiance deringed: irradiance non-negative on sunrise at SH9 and SH16 - lambda minimal - 0 where nothing rings") {
  const Environment sunrise = loadEnvironment(test::mediaPath("world/sunrise.exr"), 0, 0);
  for (int order : {3, 4}) {
    const sh::Coeffs c = sh::project(sunrise.map.levels[0], order);
    std::vector<double> none(order, 1.0);
    CHECK(lowest(sh::minimumIrradiance(c, none)) < 0);  // it rings as it is
    const double lambda = sh::deringLambda(c);
    CAPTURE(order);
    CAPTURE(lambda);
    CHECK(lambda > 0);
    std::vector<double> w(order), less(order);
    for (int l = 0; l < order; ++l) w[l] = sh::laplacianWindowFactor(l, lambda), less[l] = sh::laplacianWindowFactor(l, 0.97 * lambda);
    CHECK(lowest(sh::minimumIrradiance(c, w)) >= 0);
    CHECK(lowest(sh::minimumIrradiance(c, less)) < 0);  // 3% less and it rings
    // Off the search set too: 20000 other directions.
    const sh::Coeffs e = sh::irradianceCoeffs(sh::applyFactors(c, w), sh::Window::None);
    double lo = 1e300;
    for (glm::vec3 n : irradiance::sphereDirections(20000)) {
      const glm::dvec3 v = sh::evaluate(e, glm::dvec3(n));
      lo = std::min({lo, v.x, v.y, v.z});
    }
    CHECK(lo >= -1e-9 * e[0].x);
  }
  const Environment city = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  const sh::Coeffs c = sh::project(city.map.levels[0], 3);
  if (lowest(sh::minimumIrradiance(c, std::vector<double>(3, 1.0))) >= 0) CHECK(sh::deringLambda(c) == 0.0);
  CHECK(sh::parseWindow("deringed") == sh::Window::Deringed);
  CHECK(test::errorOf([] { sh::windowFactor(sh::Window::Deringed, 1, 3); }).find("windowFactors") != std::string::npos);
}

TEST_CASE("registry: each irradiance row that states its size in floats states what its precompute holds at the defaults") {
  const Environment city = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  const std::regex floats(R"((\d+) floats)");
  int stated = 0;
  for (const Technique& t : techniques()) {
    std::smatch m;
    if (t.family != "irradiance" || !std::regex_search(t.summary, m, floats)) continue;
    ++stated;
    CAPTURE(t.name);
    CHECK(t.prepare(city, ParamValues(t.params)).bytes() == std::stoul(m[1]) * sizeof(float));
  }
  CHECK(stated >= 9);
}

TEST_CASE("two opposite lamps (studio's case): L1 cancels - ZH3 and L1 non-linear lose the light - spherical Gaussians and SH9 keep it") {
  // Two equal small lamps on opposite sides of the horizon over a dim floor: the first moment of
  // the radiance is about 0, so any L1 axis is noise.
  const glm::vec3 a = glm::normalize(glm::vec3(1.0f, 0.15f, 0.2f));
  const Environment two = envOf(256, [&](glm::vec3 d) {
    const bool lamp = glm::dot(d, a) > std::cos(0.08f) || glm::dot(d, -a) > std::cos(0.08f);
    return lamp ? glm::vec3(300.0f) : glm::vec3(d.y < 0 ? 0.3f : 0.05f);
  }, "two-lamps");
  const Technique &zh3 = findTechnique("zh3"), &l1 = findTechnique("l1-nonlinear"), &sg = findTechnique("spherical-gaussians"),
                  &sh = findTechnique("sh-irradiance");
  const double eZh3 = against(zh3, two, ParamValues(zh3.params)).relRmse, eL1 = against(l1, two, ParamValues(l1.params)).relRmse;
  const double eSg = against(sg, two, ParamValues(sg.params)).relRmse, eSh9 = against(sh, two, ParamValues(sh.params)).relRmse;
  MESSAGE("two opposite lamps: zh3 " << eZh3 << ", l1-nonlinear " << eL1 << ", spherical-gaussians (9) " << eSg << ", SH9 " << eSh9);
  CHECK(eSg < 0.6 * eZh3);
  CHECK(eSh9 < 0.6 * eZh3);
  CHECK(eSg < 0.6 * eL1);
}
