// The CPU twins against independent expectations (the GPU is checked against the twins).
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <filesystem>
#include <fstream>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "technique/registry.h"

using namespace shadelab;

// An environment whose radiance encodes its direction: L(d) = d + 2 (all positive).
static Environment directionEnv(int h) {
  Image img(2 * h, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < 2 * h; ++x)
      img.at(x, y) = mapping::equirectUvToDir({(x + 0.5f) / (2 * h), (y + 0.5f) / h}) + glm::vec3(2.0f);
  return makeEnvironment(std::move(img), 0, 0, "direction-env");
}

static glm::vec3 evalTwin(const Technique& t, const Environment& env, glm::vec3 n, glm::vec3 v,
                          const ParamValues& params) {
  const Precomputed pre = t.prepare(env, params);
  Surface s{};
  s.normal = glm::normalize(n);
  s.view = glm::normalize(v);
  return t.cpu(ShadeInputs{params, pre, env})(s);
}

TEST_CASE("equirect-mirror: looks up the reflected direction r = 2(n.v)n - v") {
  const Environment env = directionEnv(512);
  const Technique& t = findTechnique("equirect-mirror");
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    glm::vec3 v = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    if (glm::dot(n, v) < 0.1f) v = glm::reflect(-v, n);  // keep v in front of the surface
    const glm::vec3 r = 2.0f * glm::dot(n, v) * n - v;
    const glm::vec3 got = evalTwin(t, env, n, v, ParamValues(t.params)) - glm::vec3(2.0f);
    CHECK(glm::length(got - glm::normalize(r)) < 0.01f);  // bilinear over 0.35 degree texels
  }
}

TEST_CASE("equirect-mirror: a rotated environment turns the reflection with it") {
  Image img = directionEnv(256).map.levels[0];
  const Environment env = makeEnvironment(img, 90.0f, 0, "rotated");
  const Technique& t = findTechnique("equirect-mirror");
  // Turning the environment +90 degrees about +Y (counter-clockwise seen from above) takes the
  // map's -Z to world -X.
  const glm::vec3 got = evalTwin(t, env, {-1, 0, 0}, {-1, 0, 0}, ParamValues(t.params)) - glm::vec3(2.0f);
  CHECK(glm::length(got - glm::vec3(0, 0, -1)) < 0.02f);
}

TEST_CASE("lambert-directional: the formula - and the ambient term from a white furnace") {
  const Technique& t = findTechnique("lambert-directional");
  const Environment furnace = makeEnvironment(Image(64, 32, glm::vec3(0.5f)), 0, 0, "furnace");
  ParamValues p(t.params);
  p.set("albedo", glm::vec3(0.5f));
  p.set("light_direction", glm::vec3(0, 1, 0));
  p.set("light_irradiance", glm::vec3(2.0f));
  p.set("ambient_reflectance", glm::vec3(0.25f));
  p.set("ambient_from_env", true);
  // Mean radiance of a constant environment is that constant.
  const glm::vec3 facing = evalTwin(t, furnace, {0, 1, 0}, {0, 1, 0}, p);
  CHECK(facing.x == doctest::Approx(0.25 * 0.5 + 0.5 / conv::kPiD * 2.0).epsilon(1e-6));
  const glm::vec3 tilted = evalTwin(t, furnace, {0, 0.5f, std::sqrt(0.75f)}, {0, 0, 1}, p);
  CHECK(tilted.x == doctest::Approx(0.25 * 0.5 + 0.5 / conv::kPiD * 2.0 * 0.5).epsilon(1e-6));
  const glm::vec3 behind = evalTwin(t, furnace, {0, -1, 0}, {0, -1, 0}, p);
  CHECK(behind.x == doctest::Approx(0.25 * 0.5).epsilon(1e-6));
  p.set("ambient_from_env", false);
  p.set("ambient_radiance", glm::vec3(0.0f));
  CHECK(evalTwin(t, furnace, {0, -1, 0}, {0, -1, 0}, p).x == 0.0f);
}

TEST_CASE("registry: every row is complete - its GLSL exists and defines shade() - its twin runs") {
  for (const Technique& t : techniques()) {
    CAPTURE(t.name);
    CHECK(!t.summary.empty());
    CHECK(t.formula != nullptr);
    CHECK(bool(t.cpu));
    CHECK(t.tolerance.reason != nullptr);
    const std::string path = std::string(SHADELAB_SOURCE_DIR) + "/glsl/" + t.glsl;
    REQUIRE(std::filesystem::exists(path));
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text.find("vec3 shade(Surface s)") != std::string::npos);
    for (const ParamSpec& p : t.params) {
      CAPTURE(p.name);
      CHECK(p.check(p.def).empty());  // defaults are in range
      CHECK(text.find("u_" + p.name) != std::string::npos);  // every parameter reaches the shader
    }
  }
}

TEST_CASE("registry: every sweep value that shadelab bench tries is accepted by its technique") {
  // A sweep value can clash with another parameter's default (a chain too deep for a face);
  // the bench would stop on it, so every case's precompute and twin must run.
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = glm::vec3(0.5f + 0.5f * float(y) / 32);
  const Environment env = makeEnvironment(img, 0, 0, "sweep-env");
  for (const Technique& t : techniques())
    for (const ParamSpec& p : t.params)
      for (const ParamValue& v : p.sweep) {
        CAPTURE(t.name);
        CAPTURE(p.name);
        CAPTURE(formatValue(p, v));
        CHECK(p.check(v).empty());
        ParamValues pv(t.params);
        pv.set(p.name, v);
        CHECK_NOTHROW({
          const Precomputed pre = t.prepare(env, pv);
          Surface s{};
          s.normal = s.view = glm::vec3(0, 1, 0);
          (void)t.cpu(ShadeInputs{pv, pre, env})(s);
        });
      }
}
