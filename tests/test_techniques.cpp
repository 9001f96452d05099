// The CPU twins against independent expectations (the GPU is checked against the twins).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <filesystem>
#include <fstream>
#include <map>

#include "core/conventions.h"
#include "config/config.h"
#include "branch_cases.h"
#include "helpers.h"
#include "render/gl_renderer.h"
#include "technique/registry.h"
#include "core/paths.h"

using namespace shadelab;

// An environment whose radiance encodes its direction: L(d) = d + 2 (all positive).
static Environment directionEnv(int h) { return makeEnvironment(test::directionImage(h), 0, 0, "direction-env"); }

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

TEST_CASE("registry: every technique measured against a reference names the question it is charted under") {
  // bench's report draws one chart per Question (technique.h): a technique with a reference but
  // no question would be measured and never charted. Exact techniques (their own reference) may
  // name none; the inspect family's visualisations name none.
  std::map<std::string, std::string> titles;
  for (const Technique& t : techniques()) {
    CAPTURE(t.name);
    if (t.family == "inspect") CHECK(t.question.id == nullptr);
    if (!t.reference && !t.question.id) continue;
    REQUIRE(t.question.id != nullptr);
    REQUIRE(t.question.title != nullptr);
    REQUIRE(t.question.measure != nullptr);
    const std::string measure = t.question.measure;
    CHECK((measure == "rel_rmse" || measure == "display_rmse"));
    // One id, one title and measure: the rows share the named constant.
    const auto [it, fresh] = titles.emplace(t.question.id, std::string(t.question.title) + "|" + measure);
    CHECK(it->second == std::string(t.question.title) + "|" + measure);
  }
}

TEST_CASE("registry: every row is complete - its GLSL exists and defines shade() - its twin runs") {
  for (const Technique& t : techniques()) {
    CAPTURE(t.name);
    CHECK(!t.summary.empty());
    CHECK(t.formula != nullptr);
    CHECK(bool(t.cpu));
    CHECK(t.tolerance.reason != nullptr);
    const std::string path = shadelab::dataDir() + "/glsl/" + t.glsl;
    REQUIRE(std::filesystem::exists(path));
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text.find("vec3 shade(Surface s)") != std::string::npos);
    // The program as it is compiled: the technique's file and what it includes.
    gl::ShaderLoader loader = labShaderLoader();
    selectTechnique(loader, t);
    const std::string program = loader.load("common/frame_fs.glsl", gl::Api::Gl33Core).text;
    for (const ParamSpec& p : t.params) {
      CAPTURE(p.name);
      CHECK(p.check(p.def).empty());  // defaults are in range
      CHECK(program.find("u_" + p.name) != std::string::npos);  // every parameter reaches the shader
    }
  }
}

// The registry's EnvironmentUse is what `eval` trusts to leave the file alone: a row that says its
// precompute and twin read no environment (or not with its flag off) must give the same values
// under two different maps, and the placeholder (NaN texels) must not reach them; a row that says
// they read one must change with it (else the data says more than the code needs).
TEST_CASE("registry: a row's environment use is what its precompute - twin - reference read") {
  const Environment a = directionEnv(32);
  Image flat(64, 32);
  for (glm::vec3& p : flat.pixels) p = glm::vec3(0.2f, 0.7f, 1.5f);
  const Environment b = makeEnvironment(flat, 0, 0, "flat-env");
  const Environment none = placeholderEnvironment("test");
  const LabConfig c = loadConfig(shadelab::dataDir() + "/config/default.toml", {}, registryCatalog());
  std::vector<glm::vec3> normals;
  for (int i = 0; i < 12; ++i) {
    const float z = -1 + (i + 0.5f) / 6, r = std::sqrt(1 - z * z), p = 2.4f * i;
    normals.push_back({r * std::cos(p), z, r * std::sin(p)});
  }
  auto values = [&](const Technique& t, const ParamValues& pv, const Environment& env, bool withReference) {
    const Precomputed pre = t.prepare(env, pv);
    const ShadeInputs in{pv, pre, env, c.lights};
    const CpuShader twin = t.cpu(in);
    const CpuShader ref = withReference && t.reference ? t.reference(in) : CpuShader{};
    std::vector<glm::vec3> out;
    for (const glm::vec3& n : normals) {
      Surface s{};
      s.position = n;  // on the unit sphere, where the lights are outside
      s.normal = s.view = n;
      out.push_back(twin(s));
      if (ref) out.push_back(ref(s));
    }
    return out;
  };
  int never = 0, flagged = 0;
  for (const Technique& t : techniques()) {
    CAPTURE(t.name);
    std::vector<ParamValues> cases{ParamValues(t.params)};
    if (t.environment.kind == EnvironmentUse::Kind::WhenFlag) {
      REQUIRE(t.param(t.environment.flag));
      cases[0].set(t.environment.flag, true);
      cases.push_back(cases[0]);
      cases[1].set(t.environment.flag, false);
      ++flagged;
    }
    never += t.environment.kind == EnvironmentUse::Kind::Never;
    for (const ParamValues& pv : cases) {
      const bool needed = t.environment.needed(pv);
      CAPTURE(needed);
      // A row that never reads the map: its reference neither. (References of the others
      // integrate the map, the flagged ambients' whatever the flag: eval does not run them.)
      const bool ref = t.environment.kind == EnvironmentUse::Kind::Never;
      const std::vector<glm::vec3> va = values(t, pv, a, ref), vb = values(t, pv, b, ref);
      bool same = true;
      for (size_t i = 0; i < va.size(); ++i) same = same && va[i] == vb[i];
      CHECK(same == !needed);
      if (!needed)
        for (const glm::vec3& v : values(t, pv, none, ref)) CHECK(std::isfinite(v.x + v.y + v.z));
    }
  }
  CHECK(never >= 8);    // the lights' BRDFs, texel-density, sh-basis, matcap
  CHECK(flagged >= 4);  // the *_from_env ambients
}

TEST_CASE("registry: every sweep value that shadelab bench tries is accepted by its technique") {
  // A sweep value can clash with another parameter's default (a chain too deep for a face);
  // the bench would stop on it, so every case's precompute and twin must run. A case that is one
  // of the branch cases (tests/branch_cases.h) runs both there, on a whole frame, in its
  // technique's "pixel diff branches" test (a throw fails it, naming the branch): here only the
  // others (a sweep value equal to the default with companions) are run.
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = glm::vec3(0.5f + 0.5f * float(y) / 32);
  const Environment env = makeEnvironment(img, 0, 0, "sweep-env");
  int swept = 0, byBranches = 0;
  for (const Technique& t : techniques()) {
    const std::vector<test::BranchCase> branches = test::branchCases(t);
    std::map<std::string, Precomputed> made;  // one precompute per key (Technique::precomputeKey)
    for (const ParamSpec& p : t.params)
      for (const ParamValue& v : p.sweep) {
        CAPTURE(t.name);
        CAPTURE(p.name);
        CAPTURE(formatValue(p, v));
        CHECK(p.check(v).empty());
        ParamValues pv(t.params);
        pv.set(p.name, v);
        for (const auto& [name, w] : p.sweepWith) pv.set(name, w);  // as the bench sets them
        ++swept;
        if (std::any_of(branches.begin(), branches.end(), [&](const test::BranchCase& c) { return c.params.all() == pv.all(); })) {
          ++byBranches;
          continue;
        }
        CHECK_NOTHROW({
          const std::string key = t.precomputeKey(pv);
          if (!made.count(key)) made.emplace(key, t.prepare(env, pv));
          Surface s{};
          s.normal = s.view = glm::vec3(0, 1, 0);
          (void)t.cpu(ShadeInputs{pv, made.at(key), env})(s);
        });
      }
  }
  MESSAGE(swept << " sweep cases, " << byBranches << " of them branch cases (run by the pixel diff tests)");
  // Keeps the saving: a sweep case no branch case holds still runs above, so none goes unchecked
  // (test_pixel_diff.cpp checks that the branch cases hold every sweep value).
  CHECK(byBranches > swept / 2);
}

namespace {
// Every texel and float of a precompute, in order.
std::vector<float> precomputedValues(const Precomputed& p) {
  std::vector<float> all;
  for (const auto& [name, c] : p.cubes)
    for (const Texture2D& f : c.faces)
      for (const Image& l : f.levels)
        for (const glm::vec3& v : l.pixels) all.insert(all.end(), {v.x, v.y, v.z});
  for (const auto& [name, t] : p.textures)
    for (const Image& l : t.levels)
      for (const glm::vec3& v : l.pixels) all.insert(all.end(), {v.x, v.y, v.z});
  for (const auto& [name, v] : p.floats) all.push_back(v);
  return all;
}

// Each branch value whose key equals the base's gives the base's precompute; returns how many.
int checkKeyedPrecomputes(const Technique& t, const ParamValues& base, const Environment& env) {
  const std::vector<float> want = precomputedValues(t.prepare(env, base));
  int unread = 0;
  for (const ParamSpec& p : t.params)
    for (const ParamValue& v : test::branchValues(p)) {
      ParamValues other = base;
      other.set(p.name, v);
      if (t.precomputeKey(other) != t.precomputeKey(base)) continue;
      CAPTURE(p.name);
      CAPTURE(formatValue(p, v));
      CHECK(precomputedValues(t.prepare(env, other)) == want);
      ++unread;
    }
  return unread;
}
}  // namespace

TEST_CASE("registry: a precompute is the same for values its key says are equal (glossy-cube's and glossy-map's two chains)") {
  // Small lobe faces (texels_per_sigma 1) and mirror (size 16) keep each precompute quick.
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) img.at(x, y) = glm::vec3(0.2f + float(x % 7) / 7, 0.5f, float(y) / 32);
  const Environment env = makeEnvironment(img, 0, 0, "key-env");
  for (const std::string technique : {"glossy-cube", "glossy-map"})
    for (const std::string chain : {"accurate", "seed"}) {
      const Technique& t = findTechnique(technique);
      ParamValues base(t.params);
      base.set("chain", ParamValue(t.param("chain")->choiceIndex(chain)));
      base.set("size", ParamValue(16));
      base.set("levels", ParamValue(4));
      base.set("texels_per_sigma", ParamValue(1.0f));
      CAPTURE(technique);
      CAPTURE(chain);
      CHECK(checkKeyedPrecomputes(t, base, env) >= 3);  // exponent and reflectance, and the other chain's parameters
    }
}

TEST_CASE("precompute: a technique's precompute sees only the parameters its key holds - reading a shading-only one fails at once") {
  Technique t;
  t.name = "probe";
  t.params = {ParamSpec::real("size", 1.0f, 0.0, 2.0, "", "read by the precompute"),
              ParamSpec::real("gain", 1.0f, 0.0, 2.0, "", "read by the shading only").shading()};
  const Environment env = directionEnv(8);
  const ParamValues values(t.params);
  t.precompute = [](const Environment&, const ParamValues& p) {
    Precomputed o;
    o.floats["u_size"] = p.real("size");
    return o;
  };
  CHECK(t.prepare(env, values).floats.at("u_size") == 1.0f);
  // A precompute reading a parameter its key leaves out would be handed back by a store at
  // another value of it: it fails instead.
  t.precompute = [](const Environment&, const ParamValues& p) {
    Precomputed o;
    o.floats["u_gain"] = p.real("gain");
    return o;
  };
  CHECK_THROWS_AS(t.prepare(env, values), InternalError);
}
