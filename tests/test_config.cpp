// Config errors name file:line:column and the key; nothing is silently defaulted.
#include <doctest/doctest.h>

#include "config/config.h"
#include "config/config_keys.h"
#include "helpers.h"
#include "technique/registry.h"
#include "core/limits.h"
#include "core/paths.h"

using namespace shadelab;
using test::errorOf;


static const std::string kBase =
    "[environment]\nfile = \"env.exr\"\n[technique]\nname = \"equirect-mirror\"\n";

static std::string writeConfig(const std::string& name, const std::string& text) {
  return test::writeFile(test::tmpDir("config-" + name) + "/c.toml", text);
}

TEST_CASE("config: the shipped default config loads") {
  const LabConfig c = loadConfig(shadelab::dataDir() + "/config/default.toml", {}, registryCatalog());
  CHECK(c.technique == "equirect-mirror");
  CHECK(c.output.width == 640);
  CHECK(c.environment.file.find("media/world/city.exr") != std::string::npos);
}

TEST_CASE("config: a minimal config gets the registry's defaults - paths are relative to the file") {
  const std::string p = writeConfig("minimal", kBase);
  const LabConfig c = loadConfig(p, {}, registryCatalog());
  CHECK(c.environment.file == (std::filesystem::path(p).parent_path() / "env.exr").string());
  CHECK(c.params.at("equirect-mirror").integer("filter") == 1);  // trilinear
  CHECK(c.backend == "osmesa");
}

TEST_CASE("config: unknown key names file:line:col and the key") {
  const std::string p = writeConfig("unknown", kBase + "[camera]\nfovy = 30\n");
  const std::string e = errorOf([&] { loadConfig(p, {}, registryCatalog()); });
  CHECK(e.find(p + ":6:1") == 0);
  CHECK(e.find("unknown key 'camera.fovy'") != std::string::npos);
  CHECK(e.find("fov_y") != std::string::npos);  // says what is known
}

TEST_CASE("config: wrong type") {
  const std::string p = writeConfig("type", kBase + "[output]\nwidth = \"wide\"\n");
  const std::string e = errorOf([&] { loadConfig(p, {}, registryCatalog()); });
  CHECK(e.find(p + ":6:9") == 0);
  CHECK(e.find("output.width must be an integer") != std::string::npos);
}

TEST_CASE("config: out of range - also for technique parameters") {
  const std::string p = writeConfig("range", kBase + "[camera]\nfov_y = 200.0\n");
  const std::string e = errorOf([&] { loadConfig(p, {}, registryCatalog()); });
  CHECK(e.find(p + ":6:9: camera.fov_y = 200 is out of range [1, 170] degrees") == 0);
  const std::string p2 = writeConfig("prange", kBase + "[params.equirect-mirror]\nreflectance = [1.0, 2.0, 0.5]\n");
  const std::string e2 = errorOf([&] { loadConfig(p2, {}, registryCatalog()); });
  CHECK(e2.find(p2 + ":6:15: params.equirect-mirror.reflectance") == 0);
  CHECK(e2.find("out of range") != std::string::npos);
  const std::string p3 = writeConfig("dir0", kBase + "[params.lambert-directional]\nlight_direction = [0, 0, 0]\n");
  CHECK(errorOf([&] { loadConfig(p3, {}, registryCatalog()); }).find("must not be the zero vector") != std::string::npos);
}

// Each ranged key of the table (config_keys.cpp) is taken at both bounds and refused just past
// them with the table's range in the message: the checker reads the table, not a range of its own.
TEST_CASE("config keys: every ranged key is checked by its row - the panel's span lies inside the range") {
  const std::string p = writeConfig("keys", kBase);
  int ranged = 0;
  for (const ConfigKey& k : configKeys()) {
    CHECK(configKey(k.key).key == k.key);
    if (!k.hasRange()) continue;
    ++ranged;
    CAPTURE(k.key);
    CHECK(k.min <= k.sliderMin());
    CHECK(k.sliderMin() < k.sliderMax());
    CHECK(k.sliderMax() <= k.max);
    const bool integer = k.type == ConfigKeyType::Integer;
    // TOML text of v: an integer, or a float with a point or exponent.
    auto text = [&](double v) {
      if (integer) return std::to_string(int(v));
      std::string t = limits::shortest(v);
      return t.find_first_of(".e") == std::string::npos ? t + ".0" : t;
    };
    for (double v : {k.min, k.max}) CHECK_NOTHROW(loadConfig(p, {k.key + " = " + text(v)}, registryCatalog()));
    const double step = integer ? 1.0 : 1e-3 * (k.max - k.min);
    for (double v : {k.min - step, k.max + step}) {
      const std::string e = errorOf([&] { loadConfig(p, {k.key + " = " + text(v)}, registryCatalog()); });
      CHECK(e.find(k.key) != std::string::npos);
      CHECK(e.find(k.rangeText()) != std::string::npos);
    }
  }
  CHECK(ranged >= 10);  // width, height, two exposures, fov, rotation, sh order, four object sizes
  CHECK_THROWS(configKey("camera.fov"));
}

TEST_CASE("config: unknown technique - unknown parameter - missing required keys - syntax error") {
  CHECK(errorOf([&] { loadConfig(writeConfig("t", "[environment]\nfile=\"a.exr\"\n[technique]\nname=\"nope\"\n"), {}, registryCatalog()); })
            .find("technique.name = 'nope' is unknown") != std::string::npos);
  CHECK(errorOf([&] { loadConfig(writeConfig("p", kBase + "[params.equirect-mirror]\nshiny = true\n"), {}, registryCatalog()); })
            .find("unknown key 'params.equirect-mirror.shiny'") != std::string::npos);
  CHECK(errorOf([&] { loadConfig(writeConfig("noenv", "[technique]\nname=\"all\"\n"), {}, registryCatalog()); })
            .find("environment.file is required") != std::string::npos);
  const std::string p = writeConfig("syntax", kBase + "[camera\n");
  CHECK(errorOf([&] { loadConfig(p, {}, registryCatalog()); }).find(p + ":5:") == 0);
  CHECK(errorOf([&] { loadConfig("/nonexistent/c.toml", {}, registryCatalog()); }).find("/nonexistent/c.toml: no such config file") == 0);
}

TEST_CASE("config: a setting nothing reads at the others is refused and every such key named") {
  // glossy-cube's and glossy-map's accurate chain reads neither levels, top_exponent nor sampling.
  const std::string p = writeConfig("unread", kBase + "[params.glossy-cube]\nchain = 'accurate'\nlevels = 5\ntop_exponent = 2\n");
  const std::string e = errorOf([&] { loadConfig(p, {}, registryCatalog()); });
  CHECK(e.find(p + ":7:") == 0);  // at the first of them
  CHECK(e.find("params.glossy-cube.levels, params.glossy-cube.top_exponent are not read with params.glossy-cube.chain = "
               "'accurate': remove them, or set params.glossy-cube.chain = 'seed'") != std::string::npos);
  CHECK(errorOf([&] { loadConfig(writeConfig("unread-map", kBase + "[params.glossy-map]\nlevels = 5\n"), {}, registryCatalog()); })
            .find("params.glossy-map.levels is not read with params.glossy-map.chain = 'accurate'") != std::string::npos);
  CHECK(errorOf([&] { loadConfig(p, {"params.glossy-cube.chain = 'seed'", "params.glossy-cube.texels_per_sigma = 2"}, registryCatalog()); })
            .find("params.glossy-cube.texels_per_sigma is not read with params.glossy-cube.chain = 'seed'") != std::string::npos);
  // What each chain reads is accepted: size (the accurate chain's mirror), the seed's own keys.
  CHECK_NOTHROW(loadConfig(p, {"params.glossy-cube.chain = 'seed'", "params.glossy-cube.sampling = 'box-mip'"}, registryCatalog()));
  CHECK_NOTHROW(loadConfig(writeConfig("read", kBase + "[params.glossy-map]\nsize = 64\ntexels_per_sigma = 2\n"), {}, registryCatalog()));
  // ggx-split-sum's samples are importance sampling's alone.
  const std::string g = writeConfig("unread-ggx", kBase + "[params.ggx-split-sum]\nsamples = 128\n");
  CHECK(errorOf([&] { loadConfig(g, {}, registryCatalog()); })
            .find("params.ggx-split-sum.samples is not read with params.ggx-split-sum.prefilter = 'blocks'") != std::string::npos);
  CHECK_NOTHROW(loadConfig(g, {"params.ggx-split-sum.prefilter = 'importance'"}, registryCatalog()));
}

TEST_CASE("config: command-line overrides are checked like the file and named by the flag") {
  const std::string p = writeConfig("over", kBase);
  const LabConfig c = loadConfig(p, {"camera.fov_y = 60", "params.equirect-mirror.filter = 'none'", "environment.file = 'x/y.exr'"}, registryCatalog());
  CHECK(c.camera.fovY == doctest::Approx(60.0f));
  CHECK(c.params.at("equirect-mirror").integer("filter") == 0);  // none
  CHECK(c.environment.file == "x/y.exr");  // relative to the working folder, not the config
  const std::string e = errorOf([&] { loadConfig(p, {"camera.fov_y=0"}, registryCatalog()); });
  CHECK(e.find("--set camera.fov_y=0: camera.fov_y = 0 is out of range") == 0);
}

// config/default.toml repeats the registry's defaults for the student to read and edit; this
// keeps the copy honest: every value it sets equals the registry row's default, so a default
// changed in one place only fails here (a technique without a [params] block is fine).
static std::vector<std::string> driftFromRegistry(const LabConfig& c) {
  std::vector<std::string> drift;
  for (const Technique& t : techniques()) {
    const ParamValues defaults(t.params);
    const auto loaded = c.params.find(t.name);
    if (loaded == c.params.end()) {
      drift.push_back(t.name + ": no parameters loaded");
      continue;
    }
    for (const ParamSpec& p : t.params) {
      const ParamValue& want = defaults.all().at(p.name);
      const ParamValue& got = loaded->second.all().at(p.name);
      const bool same = p.type == ParamType::Direction  // the loader stores a direction normalised
                            ? glm::length(std::get<glm::vec3>(got) - glm::normalize(std::get<glm::vec3>(want))) < 1e-6f
                            : got == want;
      if (!same)
        drift.push_back("params." + t.name + "." + p.name + " = " + formatValue(p, got) + ", the registry's default is " +
                        formatValue(p, want));
    }
  }
  return drift;
}

TEST_CASE("config: default.toml agrees with every registry default - and a drift is caught") {
  const std::string path = shadelab::dataDir() + "/config/default.toml";
  const std::vector<std::string> drift = driftFromRegistry(loadConfig(path, {}, registryCatalog()));
  for (const std::string& d : drift) MESSAGE("config/default.toml: " << d);
  CHECK(drift.empty());
  // The check can fail: one value moved off its default is named.
  const std::vector<std::string> moved =
      driftFromRegistry(loadConfig(path, {"params.phong.exponent = 33.0"}, registryCatalog()));
  REQUIRE(moved.size() == 1);
  CHECK(moved[0].find("params.phong.exponent") == 0);
}

TEST_CASE("params: a choice is read by its option's name - choiceAs names every option or fails") {
  enum class Horizon { Clip, Table, Analytic };
  const std::vector<ParamSpec> specs = {ParamSpec::choice("horizon", {"clip", "sphere-table", "sphere-analytic"}, 0, "h")};
  ParamValues p(specs);
  auto named = [&] {
    return p.choiceAs<Horizon>("horizon", {{"sphere-analytic", Horizon::Analytic}, {"clip", Horizon::Clip}, {"sphere-table", Horizon::Table}});
  };
  CHECK(p.choice("horizon") == "clip");
  CHECK(named() == Horizon::Clip);
  p.set("horizon", 2);  // stored as the option's index, as the config and the panel set it
  CHECK(p.choice("horizon") == "sphere-analytic");
  CHECK(named() == Horizon::Analytic);
  // An option left out, misspelt or named twice is the code's error, never a default.
  CHECK_THROWS_AS(p.choiceAs<Horizon>("horizon", {{"clip", Horizon::Clip}, {"sphere-analytic", Horizon::Analytic}}), InternalError);
  CHECK_THROWS_AS(p.choiceAs<Horizon>("horizon", {{"clip", Horizon::Clip}, {"sphere-tabel", Horizon::Table},
                                                  {"sphere-analytic", Horizon::Analytic}}), InternalError);
  CHECK_THROWS_AS(p.choiceAs<Horizon>("horizon", {{"clip", Horizon::Clip}, {"clip", Horizon::Table},
                                                  {"sphere-table", Horizon::Table}, {"sphere-analytic", Horizon::Analytic}}), InternalError);
  CHECK_THROWS_AS(p.choice("nope"), InternalError);
}
