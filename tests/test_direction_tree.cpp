// The fast environment references against the brute force over every texel, their slow check:
// the clamped cosine (every irradiance reference: GroundTruth's rows) and the glossy lobes (the
// glossy chains' reference: SH by Funk-Hecke and the texels' cone tree), on the shipped maps,
// rotated, and on small maps built to break them (8 x 4 and 64 x 32, constant and with one hot texel).
#include <doctest/doctest.h>

#include <cmath>

#include "glossy/glossy_reference.h"
#include "glossy/prefilter.h"
#include "helpers.h"
#include "irradiance/ground_truth.h"

using namespace shadelab;

namespace {

// A float sum against a double one over up to 2M texels, in another order: 1e-6 of the whole.
constexpr double kSummationTolerance = 1e-6;

double relDiff(glm::dvec3 a, glm::dvec3 b, double scale) { return glm::length(a - b) / std::max(scale, 1e-300); }

std::vector<glm::dvec3> directions(int n) {
  std::vector<glm::dvec3> out;
  for (const glm::vec3& d : irradiance::sphereDirections(n)) out.emplace_back(d);
  out.emplace_back(0, 1, 0), out.emplace_back(0, -1, 0), out.emplace_back(1, 0, 0), out.emplace_back(0, 0, -1);
  return out;
}

std::vector<Environment> hardMaps() {
  std::vector<Environment> maps;
  maps.push_back(makeEnvironment(Image(8, 4, glm::vec3(1.0f)), 0, 0, "ones-8x4"));
  Image hot(8, 4, glm::vec3(0.01f));
  hot.at(5, 1) = glm::vec3(1000.0f);
  maps.push_back(makeEnvironment(std::move(hot), 0, 0, "hot-8x4"));
  maps.push_back(makeEnvironment(Image(64, 32, glm::vec3(1.0f)), 0, 0, "ones-64x32"));
  Image hot64(64, 32, glm::vec3(0.02f));
  hot64.at(40, 9) = glm::vec3(33000.0f);
  maps.push_back(makeEnvironment(std::move(hot64), 0, 0, "hot-64x32"));
  return maps;
}

}  // namespace

TEST_CASE("direction tree: irradiance equals the brute force over every texel on shipped and small maps (rotated)") {
  std::vector<Environment> maps = hardMaps();
  for (const char* m : {"city", "sunrise", "studio"})
    maps.push_back(loadEnvironment(test::mediaPath(std::string("world/") + m + ".exr"), 30.0f, 0.0f, {0.3f, 1.0f, 0.2f}));
  for (const Environment& env : maps) {
    const irradiance::GroundTruth gt(env);
    double worst = 0;
    for (const glm::dvec3& n : directions(300)) {
      const glm::dvec3 fast = gt.irradiance(glm::vec3(n)), slow = gt.irradianceBrute(glm::vec3(n));
      worst = std::max(worst, relDiff(fast, slow, glm::length(gt.irradianceBrute(glm::vec3(0, 1, 0))) + glm::length(slow)));
    }
    INFO(env.path << ": worst " << worst);
    CHECK(worst <= kSummationTolerance);
  }
}

TEST_CASE("direction tree: point sources (a reduced map) sum as their brute force - the cone tree's horizon test") {
  // The irradiance map's reduced source goes through the cone tree (clampedCosineSum), not rows.
  std::vector<glm::vec3> dirs, flux;
  int k = 0;
  for (const glm::vec3& d : irradiance::sphereDirections(5000)) {
    dirs.push_back(d);
    flux.push_back(glm::vec3(0.01f + 0.001f * float(k % 7), 0.02f, k == 1234 ? 500.0f : 0.005f));
    ++k;
  }
  const irradiance::GroundTruth gt(dirs, flux);
  double worst = 0;
  for (const glm::dvec3& n : directions(300)) {
    // In double here: the brute force sums its one row of 5000 sources in float (1e-6 off).
    glm::dvec3 slow(0.0);
    for (size_t i = 0; i < dirs.size(); ++i) slow += std::max(glm::dot(n, glm::dvec3(dirs[i])), 0.0) * glm::dvec3(flux[i]);
    worst = std::max(worst, relDiff(gt.irradiance(glm::vec3(n)), slow, glm::length(slow) + 1e-3));
  }
  INFO("worst " << worst);
  CHECK(worst <= kSummationTolerance);
}

TEST_CASE("direction tree: glossy lobes within their stated tolerance of the brute force from exponent 1 to 1e5") {
  std::vector<Environment> maps = hardMaps();
  for (const char* m : {"city", "sunrise"}) maps.push_back(loadEnvironment(test::mediaPath(std::string("world/") + m + ".exr"), 0, 0));
  for (const Environment& env : maps) {
    const Image& img = env.map.levels[0];
    const glossy::Source src = glossy::equirectSource(img);
    const DirectionTree tree = glossy::equirectTree(img);
    for (glossy::Lobe lobe : {glossy::Lobe::Phong, glossy::Lobe::Gauss})
      for (double e : {1.0, 8.0, 64.0, 128.0, 1000.0, 1e5}) {
        const glossy::LobeConvolution conv(img, lobe, e);
        double worstTree = 0, worstConv = 0;
        for (const glm::dvec3& r : directions(40)) {
          const glm::dvec3 slow = glossy::bruteForce(src, r, lobe, e);
          const double scale = glm::length(slow) + 1e-3 * glm::length(glossy::bruteForce(src, r, lobe, 1.0));
          worstTree = std::max(worstTree, relDiff(glossy::lobeMean(tree, r, lobe, e), slow, scale));
          worstConv = std::max(worstConv, relDiff(conv(r), slow, scale));
        }
        INFO(env.path << " " << glossy::lobeName(lobe) << " e = " << e << ": tree " << worstTree << ", SH order " << conv.shOrder()
                      << ": " << worstConv);
        // The tree's bound is relTol of this pixel's S and of its W: 2 relTol of their ratio.
        CHECK(worstTree <= 2 * glossy::kLobeTreeTolerance + kSummationTolerance);
        // The series' tail is kLobeShTail of lambda_0 times the whole map's flux (S) and solid
        // angle (W), against this pixel's: a factor 4 pi (mean / local + 1), bounded on these maps
        // (the 33000-bright texel of hot-64x32 is summed whole: a small map).
        CHECK(worstConv <= 2 * glossy::kLobeTreeTolerance + kSummationTolerance);
      }
  }
}

TEST_CASE("glossy reference: a lobe narrower than a texel on small maps returns the map (constant) and converges") {
  // Texel-centre sums miss such a lobe (no centre within its cut: 0 where the map is 1); the
  // quadrature over the lobe on the bilinear map returns a constant map exactly.
  for (int h : {4, 32}) {
    const Image ones(2 * h, h, glm::vec3(1.0f));
    for (double e : {1e4, 1e5}) {
      REQUIRE(glossy::LobeQuadrature::needed(ones, e, 1));
      for (glossy::Lobe lobe : {glossy::Lobe::Phong, glossy::Lobe::Gauss}) {
        const glossy::LobeQuadrature q(ones, lobe, e, 1);
        for (const glm::dvec3& r : directions(20)) CHECK(glm::length(q(r) - glm::dvec3(1.0)) <= 1e-6);
      }
    }
  }
  // A map with a gradient: quality 1 against 4 agree (the quadrature has converged on the bilinear map).
  Image ramp(16, 8);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 16; ++i) ramp.at(i, j) = glm::vec3(float(i + 1), float(j + 1), float((i * j) % 5 + 1));
  const glossy::LobeQuadrature q1(ramp, glossy::Lobe::Phong, 1e5, 1), q4(ramp, glossy::Lobe::Phong, 1e5, 4);
  for (const glm::dvec3& r : directions(20)) CHECK(glm::length(q1(r) - q4(r)) <= 1e-4 * glm::length(q4(r)));
}
