// The GGX split sum (src/brdf/dfg.h, src/glossy/split_sum.h, the ggx-split-sum technique): the
// DFG quadrature against itself at more nodes and against an independent hemisphere quadrature,
// the table's depths, the white furnace with and without multiple scattering, the prefilter and
// the per-pixel reference against closed forms, and the Phong exponent matched to a roughness.
#include <doctest/doctest.h>

#include <cmath>

#include "brdf/dfg.h"
#include "brdf/ggx_microfacet.h"
#include "glossy/split_sum.h"
#include "core/diff.h"
#include "helpers.h"
#include "irradiance/ground_truth.h"
#include "mapping/equirect.h"
#include "mapping/maps.h"
#include "scene/lights.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

// The directional albedo int f (n.l) dl with Schlick's F of f0 (1: F = 1) by Gauss-Legendre over l about the mirror
// direction (split where GGX's peak sits), independent of ggx::splitSumDfg's half-vector rule.
double albedoByQuadrature(double nv, double alpha, int nodes, double f0 = 1.0) {
  const GaussLegendre rule(nodes);
  const glm::dvec3 n(0, 0, 1), v(std::sqrt(1 - nv * nv), 0, nv);
  const double th = -std::acos(nv);  // rotates the pole onto r = (-v.x, 0, v.z)
  const double split = std::max(0.0, 1.0 - 40.0 * alpha * alpha);
  double acc = 0.0;
  for (auto [lo, hi] : {std::pair{-1.0, split}, std::pair{split, 1.0}})
    for (int i = 0; i < nodes; ++i) {
      const double c = 0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.x[i], s = std::sqrt(std::max(1 - c * c, 0.0));
      for (int j = 0; j < nodes; ++j) {
        const double phi = conv::kPiD * (1.0 + rule.x[j]);
        const glm::dvec3 local(s * std::cos(phi), s * std::sin(phi), c);
        const glm::dvec3 l(std::cos(th) * local.x + std::sin(th) * local.z, local.y, -std::sin(th) * local.x + std::cos(th) * local.z);
        if (l.z > 0) acc += ggx::ggxSpecular(n, v, l, glm::dvec3(f0), alpha).x * l.z * 0.5 * (hi - lo) * rule.w[i] * conv::kPiD * rule.w[j];
      }
    }
  return acc;
}

// The mean of r.l under the prefilter's kernel D(h) (r.l)+ dl (n = v = r). Over D's inverse
// transform (u1, u2), D (n.h) dOmega_h = du1 du2 and dOmega_l = 4 (r.h) dOmega_h, so the kernel's
// measure is 4 (r.l) du1 du2; u1 = 1 - t^2 puts the nodes where the lobe reaches the horizon.
double prefilterMeanCosine(double alpha) {
  const double a2 = alpha * alpha;
  double num = 0.0, den = 0.0;
  constexpr int kU = 1 << 18;
  for (int i = 0; i < kU; ++i) {
    const double t = (i + 0.5) / kU, u1 = 1.0 - t * t, c2 = (1.0 - u1) / (1.0 + (a2 - 1.0) * u1), rl = 2.0 * c2 - 1.0;
    if (rl > 0.0) num += 2.0 * t * rl * rl, den += 2.0 * t * rl;
  }
  return num / den;
}

// The prefilter integral P(r) = int L D(h) (r.l)+ dl / int D(h) (r.l)+ dl (n = v = r) by brute
// force over an equirect map constant over each texel, every texel cut into m x m sub-texels of
// their exact solid angle: independent of the chain, its cube and its filter.
glm::dvec3 prefilterByBruteForce(const Image& map, glm::dvec3 r, double alpha, int m) {
  const double a2 = alpha * alpha, dPhi = 2.0 * conv::kPiD / (map.width * m), dTheta = conv::kPiD / (map.height * m);
  glm::dvec3 sum(0.0);
  double norm = 0.0;
  for (int y = 0; y < map.height * m; ++y) {
    const double t0 = y * dTheta, theta = t0 + 0.5 * dTheta, omega = (std::cos(t0) - std::cos(t0 + dTheta)) * dPhi;
    for (int x = 0; x < map.width * m; ++x) {
      const double phi = (x + 0.5) * dPhi - conv::kPiD;  // equirect.h: u = 0.5 + atan2(x, -z) / 2pi
      const glm::dvec3 l(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const double c = glm::dot(r, l);
      if (!(c > 0.0)) continue;
      const double t = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0, w = omega * c / (t * t);  // D(h) (r.l), (r.h)^2 = (1 + r.l) / 2
      sum += w * glm::dvec3(map.at(x / m, y / m));
      norm += w;
    }
  }
  return sum / norm;
}

// The lab's small synthetic maps (256 x 128): a sun of 3 degrees' radius, 30 degrees up, 200 x a
// blue sky that brightens towards the horizon over a dim ground; and a checker of 16 x 8 squares, 1 and 0.05.
Image sunAndSky(float sky = 1.0f) {
  Image img(256, 128);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.6, std::tan(conv::kPiD / 6), -0.8));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const glm::dvec3 d(mapping::equirectUvToDir({(x + 0.5f) / img.width, (y + 0.5f) / img.height}));
      glm::vec3 l = sky * (d.y > 0 ? glm::vec3(0.3f, 0.5f, 1.0f) * float(0.4 + 0.6 * (1.0 - d.y)) : glm::vec3(0.12f, 0.1f, 0.08f));
      if (glm::dot(d, sun) > std::cos(3.0 * conv::kPiD / 180)) l = glm::vec3(200.0f, 190.0f, 170.0f);
      img.at(x, y) = l;
    }
  return img;
}
Image checker() {
  Image img(256, 128);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) img.at(x, y) = glm::vec3(((x / 16 + y / 16) % 2) ? 1.0f : 0.05f);
  return img;
}

}  // namespace

TEST_CASE("split sum: the reference's DFG over n.v (glossy::DfgOverNv) holds the k = 48 rule between its nodes") {
  // Measured 1.0e-6 (the rule's own roughness-0.1 wiggle near n.v = 1 is 8e-7); nodes uniform
  // in sqrt(n.v) instead of (n.v)^(1/4) read 1.2e-4 at roughness 0.02, grazing.
  constexpr double kTableTol = 3e-6;
  double worst = 0;
  for (double r : {0.02, 0.1, 0.4, 0.7, 1.0}) {
    const glossy::DfgOverNv table(r * r, 48);
    for (int j = 0; j <= 1000; ++j) {
      const double nv = std::pow(j / 1000.0, 2.0);  // dense at grazing
      const glm::dvec2 d = table(nv) - ggx::splitSumDfg(nv, r * r, 48);
      const double e = std::max(std::abs(d.x), std::abs(d.y));
      worst = std::max(worst, e);
      CAPTURE(r);
      CAPTURE(nv);
      CHECK(e <= kTableTol);
    }
  }
  MESSAGE("DFG table against the rule: worst abs error " << worst);
}

TEST_CASE("split sum: the DFG quadrature converges - 48 nodes against 512 - grazing included") {
  double worstGrazing = 0, worst = 0;
  for (double nv : {0.002, 0.005, 0.02, 0.1, 0.3, 0.6, 1.0})
    for (double r : {0.02, 0.05, 0.1, 0.3, 0.6, 1.0}) {
      const double a = r * r;
      const glm::dvec2 fine = ggx::splitSumDfg(nv, a, 512), d = ggx::splitSumDfg(nv, a, 48) - fine;
      const double e = std::max(std::abs(d.x), std::abs(d.y));
      (nv < 0.01 ? worstGrazing : worst) = std::max(nv < 0.01 ? worstGrazing : worst, e);
      CHECK(fine.x >= 0.0);
      CHECK(fine.y >= 0.0);
      CHECK(fine.x + fine.y <= 1.0 + 1e-6);  // single scattering loses energy, never gains it
    }
  MESSAGE("DFG at 48 nodes against 512: worst abs error " << worst << " (n.v >= 0.02), " << worstGrazing << " (n.v < 0.01)");
  CHECK(worst < 3e-4);
  CHECK(worstGrazing < 5e-4);
}

TEST_CASE("split sum: A + B is the directional albedo by an independent quadrature over l") {
  for (double nv : {0.15, 0.5, 0.9})
    for (double r : {0.2, 0.5, 1.0}) {
      const glm::dvec2 ab = ggx::splitSumDfg(nv, r * r, 128);
      const double q = albedoByQuadrature(nv, r * r, 300);
      CAPTURE(nv);
      CAPTURE(r);
      CHECK(ab.x + ab.y == doctest::Approx(q).epsilon(2e-4));
    }
  // Smooth limits: a mirror keeps all the energy (A + B -> 1 as roughness -> 0), A -> F0 weight 1 at normal incidence.
  const glm::dvec2 mirror = ggx::splitSumDfg(1.0, 1e-4);
  CHECK(mirror.x == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(mirror.y == doctest::Approx(0.0).epsilon(1e-6));
}

TEST_CASE("split sum: the DFG table holds the quadrature at its texel centres (i / (n - 1)) - quantised to its depth") {
  const Texture2D f = dfg::table(16, dfg::Depth::Float), h = dfg::table(16, dfg::Depth::Half), b = dfg::table(16, dfg::Depth::Unorm8);
  double worst8 = 0, worstHalf = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const double nv = i / 15.0, r = j / 15.0;
      const glm::dvec2 ab = ggx::splitSumDfg(nv, r * r);
      const glm::vec3 tf = f.levels[0].at(i, j), th = h.levels[0].at(i, j), tb = b.levels[0].at(i, j);
      CHECK(tf.x == float(ab.x));
      CHECK(tf.y == float(ab.y));
      // 8-bit: a multiple of 1/255, at most half a step off.
      CHECK(std::abs(tb.x * 255 - std::round(tb.x * 255)) < 1e-4);
      worst8 = std::max({worst8, std::abs(tb.x - ab.x), std::abs(tb.y - ab.y)});
      worstHalf = std::max({worstHalf, std::abs(th.x - ab.x) / std::max(ab.x, 1e-3), std::abs(th.y - ab.y) / std::max(ab.y, 1e-3)});
    }
  CHECK(worst8 <= 0.5 / 255 + 1e-6);
  CHECK(worst8 > 0.1 / 255);  // it does round
  CHECK(worstHalf <= 1.0 / 2048 + 1e-6);
  CHECK(test::errorOf([] { dfg::table(1, dfg::Depth::Float); }).find("DFG table") != std::string::npos);
  // A lookup between texels is bilinear in the table's coordinates (n.v, roughness).
  const glm::vec3 mid = f.bilinear(0, dfg::tableUv(0.5f / 15, 0.0f, 16));
  CHECK(mid.x == doctest::Approx(0.5 * (f.levels[0].at(0, 0).x + f.levels[0].at(1, 0).x)).epsilon(1e-6));
}

TEST_CASE("split sum: the DFG table is exact at its four corners - every size and depth") {
  // The corners against the quadrature at 512 nodes: what the lookup returns there is the texel
  // itself, so only the depth's rounding and the table's own 48 nodes stand between them.
  // Tolerances: 8-bit half a step (0.5/255); half 2^-11 relative (10-bit mantissa, round to
  // nearest); float 1e-6 (float storage). Plus kQuadrature, the table's 48 nodes against 512 at
  // the corners: measured 5.9e-6 at n.v = 0 (splitSumDfg's grazing limit n.v = 1e-6), 5e-9 at 1.
  constexpr double kQuadrature = 1e-5;
  std::string report;
  for (int size : {16, 32, 128}) {
    double essError[3] = {0, 0, 0};
    for (dfg::Depth depth : {dfg::Depth::Unorm8, dfg::Depth::Half, dfg::Depth::Float}) {
      const Texture2D t = dfg::table(size, depth);
      for (float nv : {0.0f, 1.0f})
        for (float r : {0.0f, 1.0f}) {
          const glm::dvec2 exact = ggx::splitSumDfg(nv, double(r) * r, 512);
          const glm::dvec2 got(glm::vec2(t.bilinear(0, dfg::tableUv(nv, r, size))));
          CAPTURE(size);
          const std::string depthName = dfg::depthName(depth);
          CAPTURE(depthName);
          CAPTURE(nv);
          CAPTURE(r);
          for (int c = 0; c < 2; ++c) {
            const double tol = kQuadrature + (depth == dfg::Depth::Unorm8 ? 0.5 / 255
                                              : depth == dfg::Depth::Half ? std::abs(exact[c]) / 2048 : 1e-6);
            CHECK(std::abs(got[c] - exact[c]) <= tol);
          }
          if (nv == 1.0f && r == 1.0f) essError[int(depth)] = std::abs((got.x + got.y) / (exact.x + exact.y) - 1.0);
        }
    }
    report += "\n  " + std::to_string(size) + "^2:";
    for (dfg::Depth depth : {dfg::Depth::Unorm8, dfg::Depth::Half, dfg::Depth::Float})
      report += " " + std::string(dfg::depthName(depth)) + " " + std::to_string(essError[int(depth)] * 100) + "%";
  }
  MESSAGE("DFG table, E_ss at n.v = 1, roughness 1 (exact " << ggx::splitSumDfg(1.0, 1.0, 512).x + ggx::splitSumDfg(1.0, 1.0, 512).y
                                                           << "), relative error of the lookup:" << report);
}

TEST_CASE("split sum: Karis's analytic DFG holds the published constants - and how far it is from the lab's table") {
  // By hand from Karis 2014's constants: r = 0.45 c0 + c1 = (0.55, 0.0301, 0.7826, -0.0301), a004 = 0.0310 at n.v = 1.
  const glm::dvec2 k = glm::dvec2(ggx::karisDfgApprox(0.45, 1.0));
  CHECK(k.x == doctest::Approx(0.7503).epsilon(1e-3));
  CHECK(k.y == doctest::Approx(0.00215).epsilon(2e-2));
  double worst = 0, mean = 0;
  int count = 0;
  for (double nv = 0.05; nv <= 1.0; nv += 0.1)
    for (double r = 0.05; r <= 1.0; r += 0.1) {
      const glm::dvec2 ab = ggx::splitSumDfg(nv, r * r), kk = glm::dvec2(ggx::karisDfgApprox(r, nv));
      const double e = std::abs((ab.x + ab.y) - (kk.x + kk.y));
      worst = std::max(worst, e), mean += e, ++count;
    }
  // It was fitted to UE4's table (separable Schlick-Smith G), not to the height-correlated Smith's.
  MESSAGE("Karis 2014 against the lab's DFG, |E_ss difference|: worst " << worst << ", mean " << mean / count);
  CHECK(mean / count > 1e-3);
}

TEST_CASE("split sum: white furnace - F0 = 1 on a white environment returns 1 with multiple scattering and E_ss without") {
  const Technique& t = findTechnique("ggx-split-sum");
  const Environment env = makeEnvironment(Image(64, 32, glm::vec3(1.0f)), 0, 0, "white");
  ParamValues p(t.params);
  p.set("size", 16);
  p.set("levels", 5);
  p.set("f0", glm::vec3(1.0f));
  p.set("dfg_size", 32);
  p.set("dfg_depth", 2);
  const Precomputed pre = t.prepare(env, p);
  std::string loss;
  for (float r : {0.02f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    p.set("roughness", r);
    for (float nv : {1.0f, 0.5f, 0.1f}) {
      Surface s{};
      s.normal = glm::vec3(0, 1, 0);
      s.view = glm::vec3(std::sqrt(1 - nv * nv), nv, 0);
      p.set("multiscatter", true);
      const float with = t.cpu(ShadeInputs{p, pre, env})(s).y;
      p.set("multiscatter", false);
      const float without = t.cpu(ShadeInputs{p, pre, env})(s).y;
      const glm::dvec2 ab = ggx::splitSumDfg(nv, double(r) * r);
      CAPTURE(r);
      CAPTURE(nv);
      const glm::vec3 table = pre.texture("u_dfgTable").bilinear(0, dfg::tableUv(nv, r, pre.texture("u_dfgTable").levels[0].width));
      CHECK(with == doctest::Approx(1.0).epsilon(2e-4));
      // Without: the table's E_ss (the chain of a white source is white).
      CHECK(without == doctest::Approx(table.x + table.y).epsilon(1e-5));
      if (r == 1.0f && nv == 1.0f) CHECK(without < 0.4);  // a rough surface seen head-on loses most
      loss += std::to_string(1.0 - (ab.x + ab.y)).substr(0, 5) + (nv == 0.1f ? "\n" : " ");
    }
  }
  MESSAGE("white furnace without multiple scattering, the loss 1 - E_ss by roughness (rows) at n.v = 1, 0.5, 0.1:\n" << loss);
}

TEST_CASE("split sum: a bilinear texel field holds the map's bilinear function - its texel means - its cells' values - a finer grid") {
  // One hot texel at the equator: its mean is 3/4 x 3/4 of it (1/8 to each side, a little
  // uneven down the column with sin theta), and the means keep its flux.
  Image hot(64, 32, glm::vec3(0.0f));
  hot.at(10, 16) = glm::vec3(1000.0f);
  const glossy::TexelField f = glossy::TexelField::equirect(hot, glossy::Reconstruction::Bilinear);
  // kFloatSums covers the sin theta weighting of the row means (about 7e-5 at the equator) and the
  // flux's 4e-4 below the texel's own (measured), more than the field's float rounding (about 1e-7).
  constexpr double kFloatSums = 1e-3;
  auto mean = [&](int x, int y) { return double(f.lr[size_t(y) * 64 + x]) / f.omega[size_t(y) * 64 + x]; };
  CHECK(mean(10, 16) == doctest::Approx(562.5).epsilon(kFloatSums));
  CHECK(mean(11, 16) == doctest::Approx(93.75).epsilon(kFloatSums));
  CHECK(mean(10, 15) == doctest::Approx(93.75).epsilon(2e-2));
  CHECK(mean(12, 16) == 0.0);
  double flux = 0.0;
  for (size_t i = 0; i < f.size(); ++i) flux += f.lr[i];
  CHECK(flux == doctest::Approx(1000.0 * mapping::equirectTexelSolidAngle(16, 64, 32)).epsilon(kFloatSums));
  // The cells read the function: a texel centre its value, midway between two their mean.
  CHECK(f.radianceAt(0, {10.5, 16.5}).x == doctest::Approx(1000.0));
  CHECK(f.radianceAt(0, {11.0, 16.5}).x == doctest::Approx(500.0));
  CHECK(f.radianceAt(0, {10.5, 17.0}).x == doctest::Approx(500.0));
  // u repeats: the last column's right half blends into the first.
  Image edge(8, 4, glm::vec3(0.0f));
  edge.at(0, 1) = glm::vec3(8.0f);
  CHECK(glossy::TexelField::equirect(edge, glossy::Reconstruction::Bilinear).radianceAt(0, {8.0, 1.5}).x == doctest::Approx(4.0));
  // On a grid 4 x finer, a map linear along the row holds the function at the finer centres (a
  // linear function's mean over a cell is its value at the centre).
  Image ramp(16, 8, glm::vec3(0.0f));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) ramp.at(x, y) = glm::vec3(float(x));
  const glossy::TexelField fine = glossy::TexelField::equirect(ramp, glossy::Reconstruction::Bilinear, 4);
  REQUIRE(fine.size() == size_t(64 * 32));
  constexpr double kRampFloat = 1e-5;  // a float mean of a linear function: rounding only
  for (int x = 4; x < 56; ++x) {  // away from the wrap, where the ramp jumps
    const size_t i = size_t(13) * 64 + x;
    CHECK(double(fine.lr[i]) / fine.omega[i] == doctest::Approx((x + 0.5) / 4.0 - 0.5).epsilon(kRampFloat));
  }
  CHECK_THROWS(glossy::TexelField::equirect(ramp, glossy::Reconstruction::TexelConstant, 2));
  // gridRadiance is radianceAt at each of subdivide's cell centres, bit for bit (the wrap's and
  // the poles' texels included; a texel-constant field its constant).
  Image noise(12, 6, glm::vec3(0.0f));
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 12; ++x) noise.at(x, y) = glm::vec3(float((x * 7 + y * 13) % 11), float(x + 1), float(y * y));
  for (const auto& [rec, factor] : {std::pair{glossy::Reconstruction::Bilinear, 1}, std::pair{glossy::Reconstruction::Bilinear, 3},
                                    std::pair{glossy::Reconstruction::TexelConstant, 1}}) {
    const glossy::TexelField g = glossy::TexelField::equirect(noise, rec, factor);
    for (size_t i : {size_t(0), size_t(g.width() - 1), size_t(g.width() + 5), g.size() - 1})
      for (int m : {1, 2, 3, 7}) {
        std::vector<glm::dvec3> grid(size_t(m) * m);
        g.gridRadiance(i, m, grid.data());
        int cell = 0, same = 0;
        g.subdivide(i, m, [&](glm::dvec3, double, glm::dvec2 at) { same += g.radianceAt(i, at) == grid[size_t(cell++)]; });
        CHECK(same == m * m);
      }
  }
}

TEST_CASE("split sum: the exact prefilter is the kernel's mean on L(d) = d + 2 - narrow lobes through the cut texels") {
  const Image img = test::directionImage(128);
  const glossy::TexelField field = glossy::TexelField::equirect(img);
  for (double r : {0.1, 0.4, 1.0}) {
    const double alpha = r * r, m = prefilterMeanCosine(alpha);
    for (glm::dvec3 d : {glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, -2, 0.5))}) {
      const glm::dvec3 got = glossy::ggxPrefilterExact(field, d, alpha), want = m * d + glm::dvec3(2.0);
      CAPTURE(r);
      CHECK(glm::length(got - want) < 3e-3);
    }
  }
  // A lobe far narrower than a texel (roughness 0.03, alpha 0.0009 against 0.025 rad texels) reads
  // the texel it points into: the source is constant over each texel.
  const glm::dvec3 centre = glm::dvec3(mapping::equirectUvToDir({(100 + 0.5f) / 256, (40 + 0.5f) / 128}));
  CHECK(glm::length(glossy::ggxPrefilterExact(field, centre, 0.0009) - glm::dvec3(img.at(100, 40))) < 3e-3);
  // A constant source returns itself exactly (the rule is normalised by its own kernel sum).
  const Image white(64, 32, glm::vec3(0.3f));
  const glossy::TexelField w = glossy::TexelField::equirect(white);
  CHECK(glossy::ggxPrefilterExact(w, glm::normalize(glm::dvec3(1, 2, 3)), 0.0004).x == doctest::Approx(0.3).epsilon(1e-5));
}

TEST_CASE("split sum: the per-pixel reference integrates f cos on a white environment to E_ss - narrow and grazing") {
  const Image white(512, 256, glm::vec3(1.0f));
  const glossy::TexelField field = glossy::TexelField::equirect(white);
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 1, -0.3));
  glm::dvec3 t = glm::normalize(glm::cross(n, glm::dvec3(1, 0, 0)));
  // Measured under 1e-4 (the sub-texels follow h's turn at grazing v, split_sum.cpp); sub-texels
  // in a fixed cone about the peak read 0.6% off at roughness 0.2 and 0.3, n.v = 0.05.
  constexpr double kWhiteRelTol = 5e-4;
  for (double r : {0.03, 0.1, 0.2, 0.3, 0.7, 1.0})
    for (double nv : {1.0, 0.5, 0.15, 0.05}) {
      const glm::dvec3 v = nv * n + std::sqrt(1 - nv * nv) * t;
      const glossy::FullIntegral full = glossy::ggxFullIntegral(field, n, v, glm::dvec3(1.0), r * r);
      const glm::dvec2 ab = ggx::splitSumDfg(nv, r * r, 128);
      CAPTURE(r);
      CAPTURE(nv);
      CHECK(std::abs(full.radiance.x / (ab.x + ab.y) - 1.0) < kWhiteRelTol);
      CHECK(full.irradiance.x == doctest::Approx(conv::kPiD).epsilon(1e-3));
    }
}

TEST_CASE("split sum: importance sampling with FIS against the exact prefilter on city") {
  const Image city = readImage(test::mediaPath("world/city.exr"));
  const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), city, "city");
  const CubeTexture box = CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * 32, 32), true);
  const glossy::TexelField field = glossy::TexelField::cube(box, 0);
  for (double r : {0.3, 0.7}) {
    double se[2] = {0, 0}, sr = 0;
    for (int q = 0; q < 64; ++q) {
      const double z = 1.0 - 2.0 * (q + 0.5) / 64, a = 2.39996 * q, s = std::sqrt(1 - z * z);
      const glm::dvec3 d(s * std::cos(a), z, s * std::sin(a));
      const glm::dvec3 want = glossy::ggxPrefilterExact(field, d, r * r);
      for (int k = 0; k < 2; ++k) {
        const glm::dvec3 e = glossy::ggxPrefilterSampled(box, d, r * r, k == 0 ? 16 : 256) - want;
        se[k] += glm::dot(e, e);
      }
      sr += glm::dot(want, want);
    }
    const double e16 = std::sqrt(se[0] / sr), e256 = std::sqrt(se[1] / sr);
    MESSAGE("FIS against exact, roughness " << r << ": 16 samples " << e16 << ", 256 samples " << e256);
    // FIS is biased (each sample reads a blurred level): measured 4.4% (0.3) and 4.7% (0.7) at 256
    // samples on a 32^2 cube of city, under 0.5% at 16384.
    CHECK(e256 < 0.06);
    CHECK(e256 < e16 / 4);
  }
}

TEST_CASE("split sum: the Phong exponent for a roughness - narrow lobes agree on the mean cosine up to GGX's tail") {
  CHECK(glossy::phongExponentForAlpha(0.1) == doctest::Approx(49.5));
  for (double r : {0.1, 0.2, 0.3}) {
    const double a = r * r, e = glossy::phongExponentForAlpha(a);
    const double phong = (e + 1) / (e + 2), ggxMean = prefilterMeanCosine(a);
    CAPTURE(r);
    // GGX's long tail pulls its mean cosine below the Phong lobe's of the same peak width.
    CHECK(ggxMean < phong);
    CHECK(1 - ggxMean < 12 * (1 - phong));
  }
}

TEST_CASE("split sum: the roughness-to-mip mappings and their inverses at the levels") {
  for (auto m : {glossy::RoughnessMip::Linear, glossy::RoughnessMip::Quadratic})
    for (int k = 0; k < 6; ++k)
      CHECK(glossy::lodForRoughness(float(glossy::roughnessForLevel(k, m, 6)), m, 5.0f) == doctest::Approx(k).epsilon(1e-5));
  CHECK(glossy::lodForRoughness(0.5f, glossy::RoughnessMip::Linear, 5.0f) == doctest::Approx(2.5f));
  CHECK(glossy::lodForRoughness(0.5f, glossy::RoughnessMip::Quadratic, 5.0f) == doctest::Approx(3.75f));
}

TEST_CASE("split sum: the chain against the ideal split at n = v - blocks within 5% RMS on a sun and a checker - FIS at 64 samples not") {
  // The ideal split: the prefilter integral at n = v = r by brute force over the map (4 x 4
  // sub-texels a texel), times (F0 A + B) by the independent quadrature over l; the technique at
  // its defaults (the chain, its mip blend, the DFG table) without multiple scattering, at
  // roughness 0.4 (between levels 3 and 4 of the quadratic mip) and 24 normals over the sphere.
  // Measured: blocks 0.039 (sun) and 0.0077 (checker); FIS at 64 samples 0.115 and 0.011.
  constexpr double kIdealRms = 0.05;  // the bound: the chain's lobe blend and bilinear taps, not its filter (0.3% a level)
  const Technique& t = findTechnique("ggx-split-sum");
  const double alpha = 0.4 * 0.4;
  const glm::vec3 f0 = ParamValues(t.params).vec("f0");
  const glm::dvec3 dfgIdeal(albedoByQuadrature(1.0, alpha, 200, f0.x), albedoByQuadrature(1.0, alpha, 200, f0.y),
                            albedoByQuadrature(1.0, alpha, 200, f0.z));
  const std::vector<glm::vec3> normals = irradiance::sphereDirections(24);
  for (const auto& [name, map] : {std::pair{std::string("sun and sky"), sunAndSky()}, std::pair{std::string("checker"), checker()}}) {
    const Environment env = makeEnvironment(map, 0, 0, name);
    std::vector<glm::dvec3> ideal;
    for (glm::vec3 n : normals) ideal.push_back(prefilterByBruteForce(map, glm::dvec3(n), alpha, 4) * dfgIdeal);
    double rms[2] = {0, 0};
    for (int method : {0, 1}) {
      ParamValues p(t.params);
      p.set("prefilter", method);  // blocks (the default), importance
      p.set("multiscatter", false);
      p.set("roughness", 0.4f);
      const Precomputed pre = t.prepare(env, p);
      const CpuShader shade = t.cpu(ShadeInputs{p, pre, env});
      std::vector<glm::vec3> got;
      for (glm::vec3 n : normals) {
        Surface s{};
        s.normal = s.view = n;
        got.push_back(shade(s));
      }
      rms[method] = diffValues(got, ideal).relRmse;
    }
    CAPTURE(name);
    MESSAGE(name << ": rel RMS against the ideal split at roughness 0.4, n = v: blocks " << rms[0] << ", FIS 64 samples " << rms[1]);
    CHECK(rms[0] < kIdealRms);
    if (name == "sun and sky") CHECK(rms[1] > kIdealRms);  // the test can fail: FIS's chain does (on the checker it passes)
  }
  // A normal 88 degrees from a sun over a black sky, at level 1's roughness (0.106, where the
  // lookup reads that level alone): only the kernel's far tail sees the sun.
  const Image map = sunAndSky(0.0f);
  const Environment env = makeEnvironment(map, 0, 0, "sun alone");
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.6, std::tan(conv::kPiD / 6), -0.8));
  const glm::dvec3 side = glm::normalize(glm::cross(sun, glm::dvec3(0, 1, 0)));
  const double far = 88.0 * conv::kPiD / 180;
  const glm::dvec3 n = std::cos(far) * sun + std::sin(far) * glm::normalize(glm::cross(side, sun));
  const float r1 = float(glossy::roughnessForLevel(1, glossy::RoughnessMip::Quadratic, 6));
  const double a1 = double(r1) * r1;
  const glm::dvec3 ideal = prefilterByBruteForce(map, n, a1, 8) * albedoByQuadrature(1.0, a1, 200, f0.x);
  double got[2];
  for (int method : {0, 1}) {
    ParamValues p(t.params);
    p.set("prefilter", method);
    p.set("multiscatter", false);
    p.set("roughness", r1);
    const Precomputed pre = t.prepare(env, p);
    Surface s{};
    s.normal = s.view = glm::vec3(n);
    got[method] = t.cpu(ShadeInputs{p, pre, env})(s).x;
  }
  MESSAGE("88 degrees from the sun, roughness " << r1 << " (red): ideal " << ideal.x << ", blocks " << got[0] << ", FIS " << got[1]);
  constexpr double kTailRel = 0.1;  // the tail read bilinearly off level 1's 64^2 faces (measured 4.5% low)
  CHECK(std::abs(got[0] / ideal.x - 1.0) < kTailRel);
}
