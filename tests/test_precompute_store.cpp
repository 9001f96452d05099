// The precompute store (report/precompute_store.h): an entry gives back exactly what was made
// (every kind of field, and the frames rendered from it), its key follows everything that
// decides the precompute and nothing else, and an entry that lies is discarded and made again.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <utility>
#include <vector>
#include <cstdlib>

#include "helpers.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "glossy/lobe_chain.h"
#include "report/precompute_store.h"
#include "technique/registry.h"

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool same(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec3)) == 0;
}
bool same(const Texture2D& a, const Texture2D& b) {
  if (a.wrapS != b.wrapS || a.wrapT != b.wrapT || a.format != b.format || a.levels.size() != b.levels.size()) return false;
  for (size_t i = 0; i < a.levels.size(); ++i)
    if (!same(a.levels[i], b.levels[i])) return false;
  return true;
}
// Every field, bit for bit.
bool same(const Precomputed& a, const Precomputed& b) {
  if (a.textures.size() != b.textures.size() || a.cubes.size() != b.cubes.size() || a.vec3s != b.vec3s || a.floats != b.floats ||
      a.vec3Arrays != b.vec3Arrays || a.derived != b.derived)
    return false;
  for (const auto& [k, t] : a.textures)
    if (!b.textures.count(k) || !same(t, b.textures.at(k))) return false;
  for (const auto& [k, c] : a.cubes) {
    if (!b.cubes.count(k) || c.faces.size() != b.cubes.at(k).faces.size()) return false;
    for (size_t f = 0; f < c.faces.size(); ++f)
      if (!same(c.faces[f], b.cubes.at(k).faces[f])) return false;
  }
  return true;
}

// One of every kind of field, odd sizes and both wraps and formats.
Precomputed everyField() {
  Precomputed p;
  Image base(5, 3);
  for (size_t i = 0; i < base.pixels.size(); ++i) base.pixels[i] = glm::vec3(float(i), 0.5f, -1.25f);
  p.textures["map"] = Texture2D::fromImage(base, Wrap::Repeat, Wrap::ClampToEdge, true);
  p.textures["flat"] = Texture2D::fromImage(Image(2, 2, glm::vec3(3)), Wrap::ClampToEdge, Wrap::ClampToEdge, false);
  p.textures["flat"].format = TexelFormat::Rgb9e5;
  p.cubes["cube"] = CubeTexture::fromFaceList(Image(24, 4, glm::vec3(0.25f)), true);
  p.vec3s["v"] = glm::vec3(1, 2, 3);
  p.floats["f"] = 0.125f;
  p.vec3Arrays["a"] = {glm::vec3(1), glm::vec3(2), glm::vec3(3)};
  p.vec3Arrays["none"] = {};
  p.derived = {"f"};
  return p;
}

}  // namespace

TEST_CASE("precompute store: an entry gives back every field bit for bit and its time") {
  const std::string dir = test::tmpDir("prestore-fields");
  const PrecomputeCache::Made m{everyField(), 42.5};
  report::writeStoredPrecompute(dir, "key-1", m);
  const auto hit = report::readStoredPrecompute(dir, "key-1");
  REQUIRE(hit);
  CHECK(same(hit->pre, m.pre));
  CHECK(hit->ms == 42.5);
  CHECK(!report::readStoredPrecompute(dir, "key-2"));  // a miss: no file
  // A precompute holding a non-finite value is not kept (a read would refuse it).
  PrecomputeCache::Made bad = m;
  bad.pre.floats["f"] = std::numeric_limits<float>::infinity();
  report::writeStoredPrecompute(dir, "key-3", bad);
  CHECK(!report::readStoredPrecompute(dir, "key-3"));
}

TEST_CASE("precompute store: real precomputes read back give the same frames") {
  const std::string dir = test::tmpDir("prestore-real");
  const Environment env = makeEnvironment(test::directionImage(16), 30.0f, 0.5f, "direction-env");
  for (const char* name : {"sh-irradiance", "cube-mirror", "ambient-cube", "glossy-cube"}) {
    CAPTURE(name);
    RenderJob job;
    job.technique = &findTechnique(name);
    job.params = ParamValues(job.technique->params);
    if (std::string(name) == "glossy-cube") job.params.set("chain", job.technique->param("chain")->choiceIndex("seed")), job.params.set("size", 16);
    job.env = &env;
    job.width = 24, job.height = 16;
    report::PrecomputeStore store(dir);
    const PrecomputeCache::Made made = store.get(job);  // made and kept
    const PrecomputeCache::Made read = report::PrecomputeStore(dir).get(job);  // another process's view: from the file
    CHECK(same(made.pre, read.pre));
    CHECK(read.ms == made.ms);
    CHECK(read.pre.technique == name);
    CHECK(same(renderCpu(job, made.pre), renderCpu(job, read.pre)));
  }
}

TEST_CASE("precompute store: glossy-cube's lobes are one entry for the mirror sizes that share them - each precompute as made without a store") {
  const std::string dir = test::tmpDir("prestore-parts");
  const Environment env = makeEnvironment(test::directionImage(16), 30.0f, 0.5f, "direction-env");
  const Technique& t = findTechnique("glossy-cube");
  auto jobAt = [&](int size) {
    RenderJob job;
    job.technique = &t;
    job.params = ParamValues(t.params);
    job.params.set("size", size);
    job.params.set("texels_per_sigma", 0.5f);  // small sharp lobes: a quick chain
    job.env = &env;
    return job;
  };
  auto entries = [&] { return std::distance(fs::directory_iterator(dir), fs::directory_iterator()); };
  const RenderJob a = jobAt(16), b = jobAt(32), c = jobAt(256);
  const PrecomputeCache::Made madeA = report::PrecomputeStore(dir).get(a);
  CHECK(entries() == 2);  // the precompute and its lobes
  const PrecomputeCache::Made madeB = report::PrecomputeStore(dir).get(b);
  CHECK(entries() == 3);  // the lobes read back, not made again
  const PrecomputeCache::Made madeC = report::PrecomputeStore(dir).get(c);
  CHECK(entries() == 5);  // 256 reaches past the others' wide source: lobes of its own
  CHECK(same(madeA.pre, t.prepare(env, a.params)));
  CHECK(same(madeB.pre, t.prepare(env, b.params)));
  CHECK(same(madeC.pre, t.prepare(env, c.params)));
  CHECK(!same(madeA.pre, madeB.pre));  // the mirrors differ
}

TEST_CASE("precompute store: a kept glossy-cube lobes part that holds a cube of another size is discarded and made again") {
  const std::string dir = test::tmpDir("prestore-part-damaged");
  const Environment env = makeEnvironment(test::directionImage(16), 30.0f, 0.5f, "direction-env");
  const Technique& t = findTechnique("glossy-cube");
  RenderJob job;
  job.technique = &t;
  job.params = ParamValues(t.params);
  job.params.set("size", 16);
  job.params.set("texels_per_sigma", 0.5f);  // small sharp lobes: a quick chain
  job.env = &env;
  const glossy::LobeChainSpec s = glossy::lobeChainSpec(job.params);
  const std::string partKey = report::precomputePartKey(job, report::environmentContentKey(env), glossy::lobesKey(s));
  const Precomputed want = t.prepare(env, job.params);
  // A well-formed entry under the part's key, its checksum right, whose lobes3 is a cube of
  // another face side (a part lacking its cubes: the test below, for every shared part).
  Precomputed resized;
  for (int k = 0; k < 2 * s.interleave; ++k) {
    const CubeTexture c = CubeTexture::fromFaceList(Image(6 * glossy::subChainTopSize(s, k), glossy::subChainTopSize(s, k)), false);
    resized.cubes["lobes" + std::to_string(k)] = k == 3 ? CubeTexture::fromFaceList(Image(6 * 3, 3), false) : c;
  }
  for (const Precomputed& bad : {resized}) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    report::writeStoredPrecompute(dir, partKey, PrecomputeCache::Made{bad, 1});
    REQUIRE(report::readStoredPrecompute(dir, partKey));  // kept, and read back as it stands
    PrecomputeCache::Made got;
    CHECK_NOTHROW(got = report::PrecomputeStore(dir).get(job));
    CHECK(same(got.pre, want));  // made again, not read
    const auto kept = report::readStoredPrecompute(dir, partKey);  // and kept in its place
    REQUIRE(kept);
    CHECK(kept->pre.cubes.count("lobes3") == 1);
    CHECK(kept->pre.cubes.at("lobes3").size() == glossy::subChainTopSize(s, 3));
  }
}

TEST_CASE("precompute store: every technique's shared part stored empty is refused by its check and made again") {
  const std::string dir = test::tmpDir("prestore-part-empty");
  const Environment env = makeEnvironment(test::directionImage(16), 30.0f, 0.5f, "direction-env");
  int parts = 0;
  for (const Technique& t : techniques()) {
    if (!t.precomputeShared) continue;
    RenderJob job;
    job.technique = &t;
    job.params = ParamValues(t.params);
    for (const ParamSpec& p : t.params)  // the smallest chain and tables: a quick precompute
      if (p.name == "size" || p.name == "texels_per_sigma")
        p.type == ParamType::Int ? job.params.set(p.name, std::max(32, int(p.min))) : job.params.set(p.name, float(p.min));
    job.env = &env;
    // The parts this precompute asks for, and what each one's check says of an empty part (a
    // check may refer to the precompute's locals: called only while its part is asked for).
    std::vector<std::pair<std::string, std::string>> asked;
    const PrecomputeParts record = [&](const std::string& key, const std::function<Precomputed()>& make, const PartCheck& check) {
      asked.emplace_back(key, check ? check(Precomputed{}) : std::string());
      return make();
    };
    const Precomputed want = t.prepare(env, job.params, &record);
    REQUIRE_MESSAGE(!asked.empty(), t.name << ": precomputeShared asks for no part");
    const std::string envKey = report::environmentContentKey(env);
    for (const auto& [part, whyNot] : asked) {
      ++parts;
      CAPTURE(t.name);
      CAPTURE(part);
      CHECK_FALSE(whyNot.empty());  // an empty part is refused, with a reason
      fs::remove_all(dir);
      fs::create_directories(dir);
      const std::string partKey = report::precomputePartKey(job, envKey, part);
      report::writeStoredPrecompute(dir, partKey, PrecomputeCache::Made{Precomputed{}, 1});
      PrecomputeCache::Made got;
      CHECK_NOTHROW(got = report::PrecomputeStore(dir).get(job));
      CHECK(same(got.pre, want));  // made again, not read
      // And kept in its place, good: read back under its check, as the store reads it.
      bool keptGood = false;
      const PrecomputeParts readBack = [&](const std::string& key, const std::function<Precomputed()>& make, const PartCheck& check) {
        if (key != part) return make();
        auto kept = report::readStoredPrecompute(dir, partKey, check);
        keptGood = bool(kept);
        return kept ? std::move(kept->pre) : make();
      };
      CHECK(same(t.prepare(env, job.params, &readBack), want));
      CHECK(keptGood);
    }
  }
  CHECK(parts >= 3);  // glossy-cube's lobes, ggx-split-sum's chain, dfg-table's exact table at least
}

TEST_CASE("precompute store: the key follows the environment's content and the values precompute reads and the technique") {
  Image img = test::directionImage(8);
  const Environment env = makeEnvironment(img, 0, 0, "a");
  const std::string k = report::environmentContentKey(env);
  CHECK(report::environmentContentKey(makeEnvironment(img, 0, 0, "another-name")) == k);  // content, not the name
  img.at(3, 2).x += 1e-3f;
  CHECK(report::environmentContentKey(makeEnvironment(img, 0, 0, "a")) != k);  // one texel
  CHECK(report::environmentContentKey(makeEnvironment(test::directionImage(8), 0, 1, "a")) != k);   // exposure
  CHECK(report::environmentContentKey(makeEnvironment(test::directionImage(8), 10, 0, "a")) != k);  // rotation
  RenderJob job;
  job.technique = &findTechnique("sh-irradiance");
  job.params = ParamValues(job.technique->params);
  job.env = &env;
  const std::string base = report::precomputeEntryKey(job, k);
  RenderJob order = job;
  order.params.set("order", 5);
  CHECK(report::precomputeEntryKey(order, k) != base);
  RenderJob shading = job;  // a shading-only parameter leaves the precompute alone
  for (const ParamSpec& p : job.technique->params)
    if (p.shadingOnly && p.type == ParamType::Color) shading.params.set(p.name, glm::vec3(0.5f));
  CHECK(report::precomputeEntryKey(shading, k) == base);
  RenderJob other = job;
  other.technique = &findTechnique("ambient-cube");
  other.params = ParamValues(other.technique->params);
  CHECK(report::precomputeEntryKey(other, k) != base);
  CHECK(base.find("/proc/self/exe") != std::string::npos);  // the binary: a rebuilt precompute is never read old
}

TEST_CASE("precompute store: an entry cut short or too long or of another key or with a wrong checksum or a NaN is discarded - a FIFO is never opened") {
  const std::string dir = test::tmpDir("prestore-bad");
  report::writeStoredPrecompute(dir, "the-key", PrecomputeCache::Made{everyField(), 3});
  std::string file;
  for (const auto& e : fs::directory_iterator(dir)) file = e.path().string();
  REQUIRE(fs::path(file).extension() == ".pre");
  const std::string good = readAll(file);
  auto damaged = [&](const std::string& bytes) {
    test::writeFile(file, bytes);
    const bool missed = !report::readStoredPrecompute(dir, "the-key");
    return missed && !fs::exists(file);  // discarded
  };
  CHECK(damaged(good.substr(0, good.size() - 5)));
  CHECK(damaged(good.substr(0, 20)));
  CHECK(damaged(good + "extra"));
  CHECK(damaged(""));
  CHECK(damaged("not a precompute at all"));
  std::string flipped = good;
  flipped[good.size() - 3] ^= 0x40;  // a value changed: the checksum catches it
  CHECK(damaged(flipped));
  std::string other = good;
  other[good.find("the-key") + 4] = 'K';
  CHECK(damaged(other));
  std::string huge = good;  // a payload length far over the file
  const uint64_t big = uint64_t(1) << 62;
  std::memcpy(huge.data() + 8 + 4 + 7, &big, 8);
  CHECK(damaged(huge));
  // A NaN under a checksum that matches (written by hand): refused value by value.
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  const size_t payloadAt = 8 + 4 + 7 + 8 + 32;
  // The last value of array "a": before array "none" (name and count, 12 bytes) and the derived names (9).
  std::memcpy(nan.data() + nan.size() - 9 - 12 - 4, &q, 4);
  const std::string sum = report::storeChecksum(nan.substr(payloadAt));
  std::memcpy(nan.data() + payloadAt - 32, sum.data(), 32);
  CHECK(damaged(nan));
  // The written entry reads back whole again.
  test::writeFile(file, good);
  CHECK(report::readStoredPrecompute(dir, "the-key"));
  fs::remove(file);
  REQUIRE(mkfifo(file.c_str(), 0644) == 0);
  CHECK(!report::readStoredPrecompute(dir, "the-key"));
  CHECK(!fs::exists(file));
}

TEST_CASE("precompute store: every command's folder - the flag or else the variable or else the user's cache folder") {
  // The variables as they were, put back whatever the checks find (other tests read them).
  const auto was = [](const char* name) { const char* v = std::getenv(name); return v ? std::optional<std::string>(v) : std::nullopt; };
  const auto put = [](const char* name, const std::optional<std::string>& v) { v ? setenv(name, v->c_str(), 1) : unsetenv(name); };
  const auto pc = was("SHADELAB_PRECOMPUTE_CACHE"), xdg = was("XDG_CACHE_HOME"), home = was("HOME");
  struct PutBack {
    std::function<void()> f;
    ~PutBack() { f(); }
  } putBack{[&] { put("SHADELAB_PRECOMPUTE_CACHE", pc), put("XDG_CACHE_HOME", xdg), put("HOME", home); }};
  setenv("SHADELAB_PRECOMPUTE_CACHE", "/tmp/pc", 1), setenv("XDG_CACHE_HOME", "/tmp/xdg", 1), setenv("HOME", "/tmp/home", 1);
  CHECK(report::precomputeCacheDir("given") == "given");
  CHECK(report::precomputeCacheDir() == "/tmp/pc");
  unsetenv("SHADELAB_PRECOMPUTE_CACHE");
  CHECK(report::precomputeCacheDir() == "/tmp/xdg/shadelab/precompute-cache");
  setenv("XDG_CACHE_HOME", "", 1);
  CHECK(report::precomputeCacheDir() == "/tmp/home/.cache/shadelab/precompute-cache");
  unsetenv("XDG_CACHE_HOME"), unsetenv("HOME");
  CHECK(report::precomputeCacheDir().empty());
  CHECK(report::precomputeCacheDir("given") == "given");
}
