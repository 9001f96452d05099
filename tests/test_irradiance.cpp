// Irradiance: the brute-force ground truth against closed forms, and every irradiance technique
// against it (white furnace, analytic skies, SH ringing on sunrise and its windowing).
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>

#include "helpers.h"
#include "irradiance/ground_truth.h"
#include "irradiance/lobe_integral.h"
#include "mapping/equirect.h"
#include "sh/sh.h"
#include "technique/registry.h"
#include "core/conventions.h"

using namespace shadelab;

namespace {

glm::vec3 evalTwin(const Technique& t, const Environment& env, glm::vec3 n, const ParamValues& p, const Precomputed& pre) {
  Surface s{};
  s.normal = glm::normalize(n);
  s.view = s.normal;
  return t.cpu(ShadeInputs{p, pre, env})(s);
}

// Sky L_s above the horizon, ground L_g below (even height: the horizon is a row boundary).
Environment skyOverGround(glm::vec3 sky, glm::vec3 ground) {
  Image img(512, 256);
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 512; ++i) img.at(i, j) = j < 128 ? sky : ground;
  return makeEnvironment(std::move(img), 0, 0, "sky-over-ground");
}

// A disc of angular radius sigma about axis, radiance L, texels covered in 8x8 subsamples.
Environment disc(glm::vec3 axis, double sigma, float L) {
  const int h = 512, w = 1024, sub = 8;
  Image img(w, h);
  const double cosS = std::cos(sigma);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      int in = 0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b)
          in += glm::dot(mapping::equirectUvToDir({(i + (a + 0.5f) / sub) / w, (j + (b + 0.5f) / sub) / h}), axis) > cosS;
      img.at(i, j) = glm::vec3(L * float(in) / (sub * sub));
    }
  return makeEnvironment(std::move(img), 0, 0, "disc");
}

// The environment's irradiance techniques (the lighting family's irradiance comes from the
// scene's lights, not the environment, so no white furnace applies to it).
std::vector<const Technique*> irradianceTechniques() {
  std::vector<const Technique*> out;
  for (const Technique& t : techniques())
    if (t.quantity == Quantity::Irradiance && t.family == "irradiance") out.push_back(&t);
  return out;
}

}  // namespace

TEST_CASE("ground truth: constant sky E = pi L - sky over ground - and a small disc - in closed form") {
  const irradiance::GroundTruth furnace(makeEnvironment(Image(1024, 512, glm::vec3(0.8f)), 0, 0, "furnace"));
  for (glm::vec3 n : irradiance::sphereDirections(40)) CHECK(furnace.irradiance(n).x == doctest::Approx(conv::kPiD * 0.8).epsilon(1e-5));

  const glm::vec3 sky(1.0f, 0.8f, 0.6f), ground(0.2f, 0.3f, 0.1f);
  const irradiance::GroundTruth sg(skyOverGround(sky, ground));
  for (glm::vec3 n : irradiance::sphereDirections(40)) {
    const double c = n.y;
    const glm::dvec3 e = conv::kPiD * (glm::dvec3(sky) * (1 + c) / 2.0 + glm::dvec3(ground) * (1 - c) / 2.0);
    CHECK(glm::length(sg.irradiance(n) - e) < 1e-4 * glm::length(e));  // midpoint rule, 256 rows
  }

  // A cap fully above the tangent plane: E = pi sin^2(sigma) L cos(theta) (Snyder 1996).
  const glm::vec3 axis = glm::normalize(glm::vec3(0.3f, 0.8f, -0.4f));
  const double sigma = 10.0 * conv::kPiD / 180;
  const irradiance::GroundTruth d(disc(axis, sigma, 5.0f));
  for (glm::vec3 n : irradiance::sphereDirections(200)) {
    const double c = glm::dot(n, axis);
    if (c < std::sin(sigma) + 0.05) continue;
    const double e = conv::kPiD * std::sin(sigma) * std::sin(sigma) * 5.0 * c;
    CHECK(d.irradiance(n).x == doctest::Approx(e).epsilon(2e-3));  // coverage sampled 8x8 per texel
  }
  CHECK(d.irradiance(-axis).x == 0.0);
}

TEST_CASE("irradiance: white furnace - every irradiance technique returns pi L at every normal") {
  const float L = 0.6f;
  const Environment furnace = makeEnvironment(Image(256, 128, glm::vec3(L)), 25, 0, "furnace");
  const auto ts = irradianceTechniques();
  CHECK(ts.size() >= 6);
  for (const Technique* t : ts) {
    for (int order : {1, 3, 8}) {
      ParamValues p(t->params);
      if (t->param("order")) p.set("order", order), p.set("window", 1);
      else if (t->param("method")) p.set("method", order == 1 ? 0 : order == 3 ? 1 : 2);  // every generation path
      else if (order != 1) continue;
      const Precomputed pre = t->prepare(furnace, p);
      for (glm::vec3 n : irradiance::sphereDirections(60)) {
        CAPTURE(t->name);
        CAPTURE(order);
        CAPTURE(n);
        const glm::vec3 e = evalTwin(*t, furnace, n, p, pre);
        // 128 rows: the SH terms of a constant map are ~1e-4 L00 by quadrature, not 0.
        CHECK(glm::length(e - glm::vec3(conv::kPiD * L)) < 2e-3f * float(conv::kPiD) * L);
      }
    }
  }
}

TEST_CASE("irradiance: hemisphere-exact and ambient-cube on sky over ground - hemisphere-sine at 0 - 90 - 180 degrees") {
  const glm::vec3 sky(1.0f, 0.8f, 0.6f), ground(0.2f, 0.3f, 0.1f);
  const Environment env = skyOverGround(sky, ground);
  const irradiance::GroundTruth gt(env);
  const Technique& exact = findTechnique("hemisphere-exact");
  const Technique& sine = findTechnique("hemisphere-sine");
  const Technique& cube = findTechnique("ambient-cube");
  ParamValues pe(exact.params), ps(sine.params), pc(cube.params);
  const Precomputed pre = exact.precompute(env, pe), pres = sine.precompute(env, ps), prc = cube.precompute(env, pc);
  CHECK(glm::length(pre.vec3s.at("u_envSkyRadiance") - sky) < 1e-4f);
  CHECK(glm::length(pre.vec3s.at("u_envGroundRadiance") - ground) < 1e-4f);
  for (glm::vec3 n : irradiance::sphereDirections(100)) {
    const glm::vec3 truth(gt.irradiance(n));
    CHECK(glm::length(evalTwin(exact, env, n, pe, pre) - truth) < 2e-4f * glm::length(truth));
    // Sky over ground depends on n.y only; the cube holds E(+-y) exactly and mixes the side
    // faces, which are (E(+y) + E(-y)) / 2: n_y^2 E(+-y) + (1 - n_y^2) E(side) is then exact
    // only on the axes; check the axes.
  }
  for (glm::vec3 a : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, -1)}) {
    const glm::vec3 truth(gt.irradiance(a));
    CHECK(glm::length(evalTwin(cube, env, a, pc, prc) - truth) < 1e-5f * glm::length(truth));
  }
  for (float deg : {0.0f, 90.0f, 180.0f}) {
    const glm::vec3 n(std::sin(glm::radians(deg)), std::cos(glm::radians(deg)), 0.0f);
    const glm::vec3 truth(gt.irradiance(n));
    CHECK(glm::length(evalTwin(sine, env, n, ps, pres) - truth) < 2e-4f * glm::length(truth));
  }
  // In between the sine form departs from the exact one (by up to ~10% of the sky/ground gap).
  const glm::vec3 n45(std::sin(glm::radians(45.0f)), std::cos(glm::radians(45.0f)), 0.0f);
  CHECK(std::abs(evalTwin(sine, env, n45, ps, pres).x - evalTwin(exact, env, n45, pe, pre).x) > 0.01f);
}

TEST_CASE("irradiance: the SH technique's order-3 R&H path equals its general recurrence path") {
  const Environment env = loadEnvironment(test::mediaPath("world/studio.exr"), 40, 0);
  const Technique& t = findTechnique("sh-irradiance");
  ParamValues p(t.params);
  p.set("order", 3);
  const Precomputed pre = t.precompute(env, p);
  for (glm::vec3 n : irradiance::sphereDirections(100)) {
    const glm::vec3 rh = evalTwin(t, env, n, p, pre);
    const glm::vec3 loop = sh::evaluateFloat(pre.vec3Arrays.at("u_shIrradiance").data(), 3, n);
    CHECK(glm::length(rh - loop) < 1e-5f * glm::length(rh) + 1e-6f);
  }
}

TEST_CASE("irradiance: SH9 on sunrise rings negative - Hann and Lanczos windows reduce it - no NaN") {
  const Environment env = loadEnvironment(test::mediaPath("world/sunrise.exr"), 0, 0);
  const Technique& t = findTechnique("sh-irradiance");
  const std::vector<glm::vec3> normals = irradiance::sphereDirections(4000);
  auto minimum = [&](int window, bool clamp) {
    ParamValues p(t.params);
    p.set("order", 3), p.set("window", window), p.set("clamp_negative", clamp);
    const Precomputed pre = t.precompute(env, p);
    float lo = 1e30f;
    for (glm::vec3 n : normals) {
      const glm::vec3 e = evalTwin(t, env, n, p, pre);
      CHECK(std::isfinite(e.x + e.y + e.z));
      lo = std::min({lo, e.x, e.y, e.z});
    }
    return lo;
  };
  const float none = minimum(0, false), hann = minimum(1, false), lanczos = minimum(2, false);
  MESSAGE("sunrise SH9 min E: none " << none << ", hann " << hann << ", lanczos " << lanczos);
  CHECK(none < 0.0f);
  CHECK(hann > none);
  CHECK(lanczos > none);
  CHECK(minimum(0, true) == 0.0f);  // the clamp policy
}

TEST_CASE("irradiance: the irradiance map's fast paths (SH-16 - downsampled source) against brute force") {
  const Technique& t = findTechnique("irradiance-map");
  for (const char* name : {"city", "sunrise"}) {
    const Environment env = loadEnvironment(test::mediaPath(std::string("world/") + name + ".exr"), 0, 0);
    ParamValues slow(t.params);
    slow.set("height", 16), slow.set("method", 0);
    const Image b = t.precompute(env, slow).textures.at("u_irradianceMap").levels[0];
    for (int method : {1, 2}) {
      ParamValues fast(t.params);
      fast.set("height", 16), fast.set("method", method);
      const Image a = t.precompute(env, fast).textures.at("u_irradianceMap").levels[0];
      double num = 0, den = 0;
      for (size_t i = 0; i < a.pixels.size(); ++i) {
        const glm::vec3 d = a.pixels[i] - b.pixels[i];
        num += glm::dot(d, d), den += glm::dot(b.pixels[i], b.pixels[i]);
      }
      CAPTURE(name);
      CAPTURE(method);
      // SH-16 leaves ~0.8% on sunrise's sun (measured, shadelab bench irradiance); the
      // downsampled source meets the 0.5% goal.
      CHECK(std::sqrt(num / den) < (method == 1 ? 1e-2 : 5e-3));
    }
  }
}

TEST_CASE("ambient-reflectance: the lobe integral (closed form in the azimuth) against the midpoint grid - n.v 0 to 1 - exponents 0 to 4096 - both lobes") {
  // The grid's own error at 400 x 800, where it is worst (measured 4.3e-5; 2.1e-4 at 96 x 192:
  // it falls as the grid grows, below).
  constexpr double kGrid = 1e-4;
  const irradiance::LobeQuadrature rule(8), fine(32);
  double worst = 0, worstSelf = 0, worstCoarse = 0;
  for (bool blinn : {false, true})
    for (double s : {0.0, 1.0, 8.0, 128.0, 512.0, 4096.0})
      for (double nv : {0.0, 0.001, 0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.999, 1.0}) {
        const double t = blinn ? irradiance::blinnPhongLobeIntegral(nv, s, rule) : irradiance::phongLobeIntegral(nv, s, rule);
        const double tf = blinn ? irradiance::blinnPhongLobeIntegral(nv, s, fine) : irradiance::phongLobeIntegral(nv, s, fine);
        const double grid = irradiance::lobeIntegralMidpoint(blinn, nv, s, 400), coarse = irradiance::lobeIntegralMidpoint(blinn, nv, s, 96);
        CAPTURE(blinn);
        CAPTURE(s);
        CAPTURE(nv);
        CAPTURE(t);
        CAPTURE(grid);
        worst = std::max(worst, std::abs(t - grid));
        worstSelf = std::max(worstSelf, std::abs(t - tf));
        worstCoarse = std::max(worstCoarse, std::abs(coarse - tf));
        CHECK(std::abs(t - grid) < kGrid);
      }
  MESSAGE("lobe integral: 8 nodes a cut against 32: " << worstSelf << "; against the 400 x 800 midpoint grid: " << worst << "; the 96 x 192 grid against 32 nodes: " << worstCoarse);
  CHECK(worstSelf < 1e-9);
  CHECK(worst < 0.5 * worstCoarse);  // the grid converges on it
  // The cost a pixel, printed (not held: the machine's load decides it): the reference's rule at
  // quality 1 against the 96 x 192 grid it replaces, over n.v in (0, 1) at the default exponent.
  for (bool blinn : {false, true}) {
    const auto t0 = std::chrono::steady_clock::now();
    double acc = 0;
    for (int i = 0; i < 2000; ++i) acc += blinn ? irradiance::blinnPhongLobeIntegral((i + 0.5) / 2000, 32, rule) : irradiance::phongLobeIntegral((i + 0.5) / 2000, 32, rule);
    const auto t1 = std::chrono::steady_clock::now();
    for (int i = 0; i < 20; ++i) acc += irradiance::lobeIntegralMidpoint(blinn, (i + 0.5) / 20, 32, 96);
    const auto t2 = std::chrono::steady_clock::now();
    MESSAGE(std::string(blinn ? "Blinn-Phong" : "Phong") << " at s = 32, us a pixel: " << std::chrono::duration<double, std::micro>(t1 - t0).count() / 2000
                                               << " (the 96 x 192 grid: " << std::chrono::duration<double, std::micro>(t2 - t1).count() / 20 << "); " << acc);
  }
}

TEST_CASE("ambient-reflectance: Lambert R_A = albedo - normalised Phong R_A = rho_d + rho_s at normal incidence - table vs hemisphere quadrature") {
  const Technique& t = findTechnique("ambient-reflectance");
  const Environment furnace = makeEnvironment(Image(64, 32, glm::vec3(2.0f)), 0, 0, "furnace");
  auto at = [&](int brdf, float s, glm::vec3 v) {
    ParamValues p(t.params);
    p.set("brdf", brdf), p.set("exponent", s), p.set("diffuse", glm::vec3(0.25f)), p.set("specular", glm::vec3(0.5f));
    const Precomputed pre = t.precompute(furnace, p);
    Surface x{};
    x.normal = glm::vec3(0, 1, 0), x.view = glm::normalize(v);
    return t.cpu(ShadeInputs{p, pre, furnace})(x).x / 2.0f;  // R_A: L_A = 2
  };
  CHECK(at(0, 32, {0.7f, 0.3f, 0}) == doctest::Approx(0.25f));
  for (float s : {1.0f, 10.0f, 100.0f, 1000.0f}) CHECK(at(1, s, {0, 1, 0}) == doctest::Approx(0.75f).epsilon(3e-3));
  // Independent check: plain midpoint quadrature of f cos over the hemisphere (n = +Y).
  for (int brdf : {1, 2})
    for (float s : {4.0f, 32.0f})
      for (float deg : {0.0f, 40.0f, 75.0f}) {
        const glm::dvec3 n(0, 1, 0), v(std::sin(glm::radians(double(deg))), std::cos(glm::radians(double(deg))), 0);
        const int rows = 400, cols = 800;
        double sum = 0;
        for (int j = 0; j < rows; ++j) {
          const double th0 = conv::kPiD / 2 * j / rows, th1 = conv::kPiD / 2 * (j + 1) / rows, th = (th0 + th1) / 2;
          const double dw = (std::cos(th0) - std::cos(th1)) * 2 * conv::kPiD / cols;
          for (int i = 0; i < cols; ++i) {
            const double ph = 2 * conv::kPiD * (i + 0.5) / cols;
            const glm::dvec3 l(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            const double lobe = brdf == 1 ? (s + 2) / (2 * conv::kPiD) * std::pow(std::max(0.0, glm::dot(glm::reflect(-v, n), l)), double(s))
                                          : (s + 8) / (8 * conv::kPiD) * std::pow(std::max(0.0, glm::dot(n, glm::normalize(l + v))), double(s));
            sum += lobe * l.y * dw;
          }
        }
        CAPTURE(brdf);
        CAPTURE(s);
        CAPTURE(deg);
        CHECK(at(brdf, s, glm::vec3(v)) == doctest::Approx(0.25 + 0.5 * sum).epsilon(5e-3));  // table bilinear in cos, log s
      }
}
