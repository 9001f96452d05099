// The LTC fit (src/brdf/ltc_table.h): a transformed cosine is a density, the fit beats its seed, and
// the shipped tables (media/ltc/) are what `shadelab ltc fit` writes (a subset of columns refitted:
// the full 64^2 fit takes minutes); refusals of bad table files.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <fstream>

#include <glm/gtc/packing.hpp>

#include "brdf/ggx_microfacet.h"
#include "brdf/ltc_table.h"
#include "core/error.h"
#include "core/image_codec.h"
#include "frame_check.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "scene/lights.h"
#include "technique/registry.h"
#include "core/paths.h"
#include "helpers.h"

using namespace shadelab;

namespace {
std::string shipped(int size, bool half) { return shadelab::dataDir() + "/media/ltc/" + ltc::tableFileName(size, half); }
}  // namespace

TEST_CASE("ltc: a transformed cosine integrates to 1 and its samples follow it") {
  const ltc::Lobe lobe = ltc::Lobe::fromParams(0.3, 0.6, -0.2, glm::normalize(glm::dvec3(0.5, 0.0, 1.0)));
  // Over the sphere in (cos theta, phi), Gauss-Legendre.
  const GaussLegendre rule(200);
  double total = 0.0;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const double c = rule.x[i], s = std::sqrt(1.0 - c * c), phi = conv::kPiD * (1.0 + rule.x[j]);
      total += lobe.eval({s * std::cos(phi), s * std::sin(phi), c}) * rule.w[i] * conv::kPiD * rule.w[j];
    }
  CHECK(total == doctest::Approx(1.0).epsilon(1e-4));
  // The mean of the samples' z against the density's.
  double meanSampled = 0.0, meanDensity = 0.0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) meanSampled += lobe.sample((i + 0.5) / 64, (j + 0.5) / 64).z / (64.0 * 64.0);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) {
      const double c = rule.x[i], s = std::sqrt(1.0 - c * c), phi = conv::kPiD * (1.0 + rule.x[j]);
      meanDensity += c * lobe.eval({s * std::cos(phi), s * std::sin(phi), c}) * rule.w[i] * conv::kPiD * rule.w[j];
    }
  CHECK(meanSampled == doctest::Approx(meanDensity).epsilon(2e-3));
}

TEST_CASE("ltc: the fit lowers the paper's error from its seed and misplaces little of the lobe at normal incidence") {
  const ltc::Table t = ltc::fitTable({8, 32, 400, {7, 2}});
  for (int i : {7, 2}) {
    const double alpha = std::max(ggx::alphaFromRoughness(ltc::texelRoughness(i, 8)), ltc::kMinAlpha);
    const ltc::Texel& x = t.at(i, 0);
    CAPTURE(i);
    // The cosine itself (m = 1) at roughness 1, and the seed scaled by alpha elsewhere, do worse.
    const double seedError = ltc::fitObjective(ltc::Lobe::fromParams(1.0, 1.0, 0.0, {0, 0, 1}), x.norm, {0, 0, 1}, alpha, 32);
    CHECK(x.objective <= seedError);
    CHECK(x.residual < 0.05);
    // At alpha = 1, n.v = 1: f = n.l / (2 pi (n.l + 1)) (D = 1/pi, V = 1/(2 (n.l + 1))), whose integral is 1 - ln 2.
    if (i == 7) CHECK(x.norm == doctest::Approx(1.0 - std::log(2.0)).epsilon(1e-4));
    else CHECK(x.norm == doctest::Approx(1.0).epsilon(0.02));
  }
  CHECK(t.at(7, 5).evaluations > 0);  // columns fitted past normal incidence
  CHECK(t.at(3, 5).evaluations == 0);  // and only those asked for
}

TEST_CASE("ltc: the shipped tables are what `shadelab ltc fit` writes (refitted columns: float exact and half its rounding)") {
  for (auto [size, columns] : {std::pair{32, std::vector<int>{31, 12, 1}}, std::pair{64, std::vector<int>{40}}}) {
    CAPTURE(size);
    const ltc::Table t = ltc::fitTable({size, 32, 400, columns});
    const std::vector<float> fitted = ltc::packTable(t);
    const std::vector<float> f = ltc::readTableFile(shipped(size, false), size);
    const std::vector<float> h = ltc::readTableFile(shipped(size, true), size);
    int compared = 0, differ = 0;
    std::string first;
    auto same = [&](int i, int j) {
      for (int half = 0; half < 2; ++half)
        for (int c = 0; c < 3; ++c) {
          const size_t k = (size_t(j) * 2 * size + half * size + i) * 3 + c;
          const float h16 = glm::unpackHalf1x16(glm::packHalf1x16(fitted[k]));
          if (f[k] != fitted[k] || h[k] != h16) {
            if (differ++ == 0)
              first = "texel (" + std::to_string(i) + ", " + std::to_string(j) + ") value " + std::to_string(half * 3 + c) +
                      ": shipped " + std::to_string(f[k]) + " / " + std::to_string(h[k]) + ", fitted " + std::to_string(fitted[k]);
          }
          ++compared;
        }
    };
    for (int i = 0; i < size; ++i) same(i, 0);  // normal incidence: every roughness
    for (int i : columns)
      for (int j = 1; j < size; ++j) same(i, j);
    CAPTURE(first);
    CHECK(differ == 0);
    CHECK(compared > 6 * size);
  }
}

TEST_CASE("ltc: a bad table file is refused with its name") {
  const std::string dir = std::string(SHADELAB_TEST_TMP) + "/ltc";
  std::filesystem::create_directories(dir);
  CHECK_THROWS_WITH_AS(ltc::readTableFile(dir + "/none.slf", 32), doctest::Contains("none.slf: no such LTC table"), Error);
  const std::vector<float> zeros(2 * 8 * 8 * 3, 0.0f);
  codec::writePackedRgb(dir + "/small.slf", "small.slf", 16, 8, zeros.data(), false);
  CHECK_THROWS_WITH_AS(ltc::readTableFile(dir + "/small.slf", 32), doctest::Contains("small.slf: an LTC table of 16x8"), Error);
  std::vector<float> nan = zeros;
  nan[5] = std::nanf("");
  codec::writePackedRgb(dir + "/nan.slf", "nan.slf", 16, 8, nan.data(), false);
  CHECK_THROWS_WITH_AS(ltc::readTableFile(dir + "/nan.slf", 8), doctest::Contains("nan.slf: texel 1 is not finite"), Error);
  {
    std::ifstream in(dir + "/small.slf", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir + "/cut.slf", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  CHECK_THROWS_WITH_AS(ltc::readTableFile(dir + "/cut.slf", 8), doctest::Contains("cut.slf: truncated"), Error);
}

namespace {
// Rect and polygon lights where LTC's cases are: a rect above the sphere, a two-sided rect whose
// back some points see, a pentagon the horizon cuts (straddling), a disc low at the side.
std::vector<Light> ltcRig() {
  Light rect = exampleLight(LightKind::Rect);
  rect.position = {0.3f, 1.8f, 0.8f}, test::setHalfEdges(rect, {0.5f, 0, 0}, {0, 0, -0.3f});  // u x v = -y: facing down
  rect.emission = glm::vec3(6.0f, 5.0f, 4.0f);
  Light back = rect;
  back.position = {-1.4f, 0.4f, 0.6f}, test::setHalfEdges(back, {0, 0.4f, 0}, {0, 0, 0.3f});  // facing +x, away from the ball
  back.twoSided = true, back.emission = glm::vec3(2.0f, 3.0f, 4.0f);
  Light poly = exampleLight(LightKind::Polygon);
  poly.vertices.clear();
  const glm::vec3 c(1.25f, -0.2f, 0.5f), u = glm::normalize(glm::vec3(0, 0, 1)), v(0, 1, 0);  // facing -x (u x v)
  for (int k = 0; k < 5; ++k) {
    const float a = 2.0f * conv::kPi * k / 5.0f;
    poly.vertices.push_back(c + 0.5f * (std::cos(a) * u + std::sin(a) * v));
  }
  poly.emission = glm::vec3(5.0f);
  Light disc = exampleLight(LightKind::Disc);
  disc.position = {-0.2f, -1.3f, 1.2f}, disc.direction = glm::normalize(glm::vec3(0, 1, -0.3f)), disc.radius = 0.4f;
  disc.emission = glm::vec3(3.0f);
  std::vector<Light> rig{rect, back, poly, disc};
  for (Light& L : rig) {
    deriveLight(L);
    REQUIRE_MESSAGE(checkLight(L).empty(), checkLight(L));
  }
  return rig;
}
}  // namespace

TEST_CASE("ltc: GL against the twin under rect - two-sided rect - straddling polygon and disc on every horizon choice") {
  const Environment env = loadEnvironment(shadelab::dataDir() + "/media/world/city.exr", 30.0f, 0.0f);
  const Technique& t = findTechnique("ltc");
  RenderJob job;
  job.technique = &t;
  job.camera = Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45};
  job.width = 96, job.height = 54;
  job.env = &env;
  job.lights = ltcRig();
  job.drawLights = true;
  std::vector<std::unique_ptr<GlRenderer>> gls;
  for (const char* b : {"osmesa", "egl"}) gls.push_back(std::make_unique<GlRenderer>(b));
  for (const char* horizon : {"clip", "sphere-table", "sphere-analytic"})
    for (const char* precision : {"float", "half"}) {
      job.params = ParamValues(t.params);
      job.params.set("horizon", t.param("horizon")->choiceIndex(horizon));
      job.params.set("precision", t.param("precision")->choiceIndex(precision));
      const Precomputed pre = precomputeFor(job);
      const Image cpu = renderCpu(job, pre);
      for (const auto& gl : gls) {
        const test::FrameVerdict v = test::judgeFrame(gl->render(job, pre), cpu, job, t.tolerance);
        CAPTURE(horizon);
        CAPTURE(precision);
        CAPTURE(gl->description());
        CAPTURE(v.why());
        CHECK(v.accepted());
        if (std::getenv("SHADELAB_PRINT_DIFFS"))
          MESSAGE(std::string(horizon) << " " << std::string(precision) << " " << gl->description().substr(0, 6) << ": object rel RMSE " << v.object.relRmse
                          << ", p99 " << v.object.p99Rel);
      }
    }
}
