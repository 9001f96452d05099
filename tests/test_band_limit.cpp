// Band-limited environments (src/scene/band_limit.h): the reconstruction against sh::evaluate,
// exact for a band-limited source, ringing reduced by the windows, the config keys, and both
// render paths showing the same band-limited background and mirror.
#include <doctest/doctest.h>

#include <cmath>

#include "frame_check.h"
#include "core/diff.h"
#include "helpers.h"
#include "mapping/equirect.h"
#include "render/gl_renderer.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "scene/band_limit.h"
#include "sh/project.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

// A bright cap of 25 degrees around a tilted axis on a dim sky: a step, where truncation rings.
glm::vec3 cap(glm::vec3 d) {
  return glm::dot(d, glm::normalize(glm::vec3(0.4f, 0.7f, -0.3f))) > std::cos(0.436f) ? glm::vec3(4.0f) : glm::vec3(0.2f);
}

glm::vec3 texelDir(const Image& m, int i, int j) {
  return mapping::equirectUvToDir({(i + 0.5f) / m.width, (j + 0.5f) / m.height});
}

}  // namespace

TEST_CASE("band limit: the map is sum w_l L_lm Y_lm at every texel (separable = direct)") {
  const Image src = test::latlong(128, cap);
  for (const sh::Window w : {sh::Window::None, sh::Window::Hann}) {
    const int order = 8;
    const sh::Coeffs c = sh::applyWindow(sh::project(src, order), w);
    const BandLimited b = bandLimitedMap(src, order, w);
    CHECK(b.map.height == 128);
    double worst = 0;
    for (int j = 0; j < b.map.height; j += 3)
      for (int i = 0; i < b.map.width; i += 5) {
        const glm::dvec3 e = glm::max(sh::evaluate(c, glm::dvec3(texelDir(b.map, i, j))), glm::dvec3(0.0));
        worst = std::max(worst, double(glm::length(glm::dvec3(b.map.at(i, j)) - e)));
      }
    CHECK(worst < 1e-4);  // float texels of values ~1
  }
}

TEST_CASE("band limit: order 1 is the mean radiance - a band-limited source comes back") {
  const Image smooth = test::latlong(128, [](glm::vec3 d) { return glm::vec3(1.0f + 0.5f * d.y + 0.3f * d.x * d.z, 1.0f, 2.0f - 0.4f * d.z); });
  const BandLimited b1 = bandLimitedMap(smooth, 1, sh::Window::None);
  CHECK(b1.map.at(3, 10).r == doctest::Approx(1.0).epsilon(2e-3));
  CHECK(b1.map.at(100, 50).b == doctest::Approx(2.0).epsilon(2e-3));
  const BandLimited b3 = bandLimitedMap(smooth, 3, sh::Window::None);
  for (const glm::ivec2 ij : {glm::ivec2(7, 3), glm::ivec2(64, 32), glm::ivec2(120, 60)}) {
    const glm::vec3 d = texelDir(b3.map, ij.x, ij.y);
    CHECK(b3.map.at(ij.x, ij.y).r == doctest::Approx(1.0f + 0.5f * d.y + 0.3f * d.x * d.z).epsilon(2e-3));
  }
}

TEST_CASE("band limit: ringing at a step - less with a Hann window than without") {
  const Image src = test::latlong(256, cap);
  // Overshoot: the largest value over the cap's 4; undershoot: texels below 0 (ringing).
  auto overshoot = [](const Image& m) {
    float v = 0;
    for (const glm::vec3& p : m.pixels) v = std::max(v, p.r);
    return v - 4.0f;
  };
  const BandLimited none = bandLimitedMap(src, 16, sh::Window::None);
  const BandLimited hann = bandLimitedMap(src, 16, sh::Window::Hann);
  const BandLimited lanczos = bandLimitedMap(src, 16, sh::Window::Lanczos);
  MESSAGE("overshoot none " << overshoot(none.map) << ", hann " << overshoot(hann.map) << ", lanczos " << overshoot(lanczos.map));
  CHECK(overshoot(none.map) > 0.2f);  // Gibbs: ~9% of the jump
  CHECK(overshoot(hann.map) < 0.5f * overshoot(none.map));
  CHECK(overshoot(lanczos.map) < overshoot(none.map));
  CHECK(none.negativeTexels > hann.negativeTexels);
}

TEST_CASE("band limit: environment.sh_order and sh_window are read and checked") {
  const TechniqueCatalog cat = registryCatalog();
  const std::string dir = test::tmpDir("band-limit-config");
  const std::string good = test::writeFile(dir + "/good.toml", "[environment]\nfile = \"e.exr\"\nsh_order = 8\nsh_window = \"hann\"\n[technique]\nname = \"equirect-mirror\"\n");
  const LabConfig c = loadConfig(good, {}, cat);
  CHECK(c.environment.shOrder == 8);
  CHECK(c.environment.shWindow == sh::Window::Hann);
  const std::string at64 = test::writeFile(dir + "/at64.toml", "[environment]\nfile = \"e.exr\"\nsh_order = 64\nrotation_axis = [1, 0, 0]\n[technique]\nname = \"equirect-mirror\"\n");
  CHECK(loadConfig(at64, {}, cat).environment.shOrder == 64);
  CHECK(loadConfig(at64, {}, cat).environment.rotationAxis == glm::vec3(1, 0, 0));
  const std::string bad = test::writeFile(dir + "/bad.toml", "[environment]\nfile = \"e.exr\"\nsh_order = 65\n[technique]\nname = \"equirect-mirror\"\n");
  const std::string e = test::errorOf([&] { loadConfig(bad, {}, cat); });
  CHECK(e.find(bad + ":3:") == 0);
  CHECK(e.find("environment.sh_order") != std::string::npos);
  const std::string bad2 = test::writeFile(dir + "/bad2.toml", "[environment]\nfile = \"e.exr\"\nsh_window = \"box\"\n[technique]\nname = \"equirect-mirror\"\n");
  CHECK(test::errorOf([&] { loadConfig(bad2, {}, cat); }).find("unknown SH window 'box'") != std::string::npos);
  const std::string bad3 = test::writeFile(dir + "/bad3.toml", "[environment]\nfile = \"e.exr\"\nsh_window = \"deringed\"\n[technique]\nname = \"equirect-mirror\"\n");
  CHECK(test::errorOf([&] { loadConfig(bad3, {}, cat); }).find("a window for irradiance") != std::string::npos);
  const std::string bad4 = test::writeFile(dir + "/bad4.toml", "[environment]\nfile = \"e.exr\"\nrotation_axis = [0, 0, 0]\n[technique]\nname = \"equirect-mirror\"\n");
  const std::string e4 = test::errorOf([&] { loadConfig(bad4, {}, cat); });
  CHECK(e4.find(bad4 + ":3:") == 0);
  CHECK(e4.find("environment.rotation_axis") != std::string::npos);
}

TEST_CASE("band limit: GL and the CPU twin show the same band-limited background and mirror") {
  EnvironmentSettings s;
  s.file = test::mediaPath("world/city.exr");
  s.rotation = 30;
  s.shOrder = 8;
  const Environment env = loadEnvironment(s);
  CHECK(env.map.height() == 128);
  const Technique& t = findTechnique("equirect-mirror");
  test::checkGlAgainstTwin(test::defaultsJob(t, env, Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45}, 320, 180), t.tolerance, {},
                           {"osmesa"});
}

TEST_CASE("environment turned about a tilted axis: GL and the CPU twin agree - background - mirror - SH - ZH3 - irradiance map") {
  EnvironmentSettings s;
  s.file = test::mediaPath("world/city.exr");
  s.rotation = 50;
  s.rotationAxis = {1, 0.3f, 0.2f};
  const Environment env = loadEnvironment(s);
  for (const char* name : {"equirect-mirror", "sh-irradiance", "zh3", "irradiance-map", "hemisphere-exact"}) {
    const Technique& t = findTechnique(name);
    const RenderJob job = test::defaultsJob(t, env, Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45}, 160, 90);
    CAPTURE(name);
    test::checkGlAgainstTwin(job, t.toleranceFor(job.params), precomputeFor(job), {"osmesa"});
  }
}

TEST_CASE("band limit: orders to 64 - the grid's own error at the lesson's setting and over the shipped maps") {
  // The grid (16 rows a band, read bilinearly) against the exact band-limited radiance: what
  // `shadelab list` and loadEnvironment state.
  double worst = 0;
  for (const std::string map : {"city", "studio", "sunrise"})
    for (int order : {2, 8, 16, 32, 64}) {
      const Environment e = loadEnvironment(test::mediaPath("world/" + map + ".exr"), 0, 0);
      const BandLimited b = bandLimitedMap(e.map.levels[0], order, sh::Window::None);
      CAPTURE(map);
      CAPTURE(order);
      CHECK(b.map.height == std::max(128, 16 * order));
      CHECK(b.gridError > 0);
      worst = std::max(worst, b.gridError);
      MESSAGE(map << " order " << order << ": grid error " << b.gridError);
    }
  CHECK(worst < kBandLimitGridErrorBound);
}
