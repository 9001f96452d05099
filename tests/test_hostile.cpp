// Hostile input (issue 12): each class of failure at its root, one case per example. Each
// case failed (crashed, wrapped, allocated or wrote NaN) before the validation layer
// (core/limits) and the output transaction (core/output_set) existed.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "config/config.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/texture.h"
#include "helpers.h"
#include "irradiance/ground_truth.h"
#include "report/results.h"
#include "scene/environment.h"
#include "technique/registry.h"
#include "core/paths.h"

using namespace shadelab;
using test::errorOf;
namespace fs = std::filesystem;

namespace {
const std::string kBase = "[environment]\nfile = \"env.exr\"\n[technique]\nname = \"equirect-mirror\"\n";
std::string configFile(const std::string& name, const std::string& text = kBase) {
  return test::writeFile(test::tmpDir("hostile-" + name) + "/c.toml", text);
}
std::string loadError(const std::vector<std::string>& sets) {
  const std::string p = configFile("sets");
  return errorOf([&] { loadConfig(p, sets, registryCatalog()); });
}
// The tiny PNG of the issue, declaring 40000x20000 (the image fuzzer's seed, after its
// format byte).
std::string pngBomb(const std::string& path) {
  std::ifstream in(shadelab::dataDir() + "/tests/fuzz/corpus/image/bomb-png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return test::writeFile(path, bytes.substr(1));
}
}  // namespace

TEST_CASE("hostile: crashes - a NaN or infinite coordinate samples inside the texture") {
  Image img(8, 4, glm::vec3(1.0f));
  const Texture2D t = Texture2D::fromImage(img, Wrap::Repeat, Wrap::ClampToEdge, true);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (glm::vec2 uv : {glm::vec2(nan, 0.5f), glm::vec2(0.5f, nan), glm::vec2(inf, -inf), glm::vec2(1e20f, -1e20f)}) {
    CHECK(t.bilinear(0, uv) == glm::vec3(1.0f));
    CHECK(t.sampleLod(uv, 2.5f) == glm::vec3(1.0f));
  }
}

TEST_CASE("hostile: crashes - non-finite and huge vectors are refused where they enter - naming the key") {
  CHECK(loadError({"camera.position=[nan,0.0,3.0]"}).find("camera.position") != std::string::npos);
  CHECK(loadError({"camera.position=[1e20,1e20,1e20]"}).find("within") != std::string::npos);
  CHECK(loadError({"camera.target=[0.0,0.0,1e39]"}).find("finite") != std::string::npos);
  CHECK(loadError({"scene.sphere.center=[inf,0.0,0.0]"}).find("scene.sphere.center") != std::string::npos);
  CHECK(loadError({"lights=[{kind='point',position=[1e20,0.0,0.0],intensity=1.0}]"}).find("lights[0].position") != std::string::npos);
  CHECK(loadError({"params.lambert-directional.light_direction=[nan,1.0,0.0]"}).find("light_direction") != std::string::npos);
  // A huge but finite direction is normalised in double (a float length overflows to Inf).
  const std::string p = configFile("dir");
  const LabConfig c = loadConfig(p, {"params.lambert-directional.light_direction=[1e20,1e20,0.0]"}, registryCatalog());
  const glm::vec3 d = c.params.at("lambert-directional").vec("light_direction");
  CHECK(d.x == doctest::Approx(std::sqrt(0.5)));
  CHECK(d.y == doctest::Approx(std::sqrt(0.5)));
  CHECK(limits::direction("--view", glm::vec3(1e20f, 0, 0)) == glm::vec3(1, 0, 0));
  CHECK(errorOf([] { limits::direction("--view", glm::vec3(0.0f)); }).find("--view") != std::string::npos);
  CHECK(errorOf([] { limits::parseVec3("1e39,0,0", "--normal"); }).find("finite") != std::string::npos);
}

TEST_CASE("hostile: crashes - a bench.json of the wrong shape is one error naming the file") {
  for (const char* text : {"[]", "{\"rows\": 5}", "{\"rows\": [{}]}", "{\"rows\": [null]}", "\"rows\"", "{",
                           "{\"rows\": [{\"env\": \"env\", \"technique\": 3}]}"}) {
    const std::string e = errorOf([&] { report::parseBenchResults(text, "r.json", "env"); });
    CHECK_MESSAGE(e.rfind("r.json", 0) == 0, text, " -> ", e);
  }
  const std::string row = R"({"technique": "sh-irradiance", "family": "irradiance", "env": "env", "param": "", "value": "",
      "precompute_ms": 1, "frame_ms_osmesa": -1, "frame_ms_egl": 2, "cpu_ms": 3, "bytes": 16, "rel_rmse": 0.1,
      "pixels": 100, "max_rel": 1, "p99_rel": 0.5, "max_abs_over_peak": 0.2, "display_rmse": 3, "display_max": 9,
      "frame_rel_rmse": 0.05, "twin_verdict": "PASS", "reference_quality": 1, "ref_pixels": 10, "ref_rel_rmse": 1e-4, "ref_p99_rel": 1e-3,
      "ref_display_rmse": 0.1, "rel_near_reference": false, "display_near_reference": false, "reference_ms": 5,
      "reference_cached": false, "exact": false})";
  const auto doc = [](const std::string& r, const std::string& schema = "\"shadelab-bench/1\"") {
    return "{\"schema\": " + schema + ", \"rows\": [" + r + "]}";
  };
  const auto rows = report::parseBenchResults(doc(row), "r.json", "env");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].bytes == 16);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string r = row;
    r.replace(r.find(from), from.size(), to);
    return r;
  };
  CHECK(errorOf([&] { report::parseBenchResults(doc(with("\"bytes\": 16", "\"bytes\": -5")), "r.json", "env"); }).find("bytes") != std::string::npos);
  // Validated as every other input: a technique this shadelab has, of its family, in a schema it reads.
  for (const auto& [text, says] : std::vector<std::pair<std::string, std::string>>{
           {doc(with("\"sh-irradiance\"", "\"no-such-technique\"")), "'no-such-technique' is no technique"},
           {doc(with("\"irradiance\"", "\"reflection\"")), "is not sh-irradiance's (irradiance)"},
           {doc(row, "\"shadelab-bench/999\""), "schema 'shadelab-bench/999'"},
           {doc(row, "1"), "schema 1 is not one"},
           {"{\"rows\": [" + row + "]}", "no \"schema\""}}) {
    const std::string e = errorOf([&] { report::parseBenchResults(text, "r.json", "env"); });
    CHECK_MESSAGE(e.rfind("r.json", 0) == 0, e);
    CHECK_MESSAGE(e.find(says) != std::string::npos, e);
  }
}

TEST_CASE("hostile: memory - an image declaring 40000x20000 is refused from its header before allocation") {
  const std::string dir = test::tmpDir("hostile-bomb");
  const std::string p = pngBomb(dir + "/bomb.png");
  CHECK(fs::file_size(p) == 68);  // 68 bytes declaring 40000x20000
  const std::string e = errorOf([&] { readImage(p); });
  CHECK(e.find(p) == 0);
  CHECK(e.find("40000x20000") != std::string::npos);
  CHECK(e.find("limit") != std::string::npos);
  CHECK(errorOf([] { limits::checkImageSize("a.exr", 8192, 4096, 4); }).empty());  // an 8K map, RGBA
  CHECK(!errorOf([] { limits::checkImageSize("a.exr", 8192, 4096, 5); }).empty());
  CHECK(!errorOf([] { limits::checkImageSize("a.exr", 8192, 8192, 3); }).empty());  // over the memory budget's limit
  CHECK(!errorOf([] { limits::checkImageSize("a.exr", 16385, 2, 3); }).empty());
  CHECK(!errorOf([] { limits::checkOutputSize("--size", 6LL * 4000, 4000); }).empty());
}

TEST_CASE("hostile: memory - text inputs over their limit are refused from their size") {
  const std::string dir = test::tmpDir("hostile-text");
  {
    std::ofstream f(dir + "/big.toml");
    f << kBase << "# " << std::string(limits::kMaxConfigBytes, 'x') << "\n";
  }
  CHECK(errorOf([&] { loadConfig(dir + "/big.toml", {}, registryCatalog()); }).find("limit") != std::string::npos);
  CHECK(loadError({"technique.name='" + std::string(10000, 'a') + "'"}).find("longer than") != std::string::npos);
  std::string many;
  for (long long i = 0; i <= limits::kMaxDirs; ++i) many += "0 1 0\n";
  CHECK(errorOf([&] { limits::parseDirs(many, "d.txt"); }).find("more than") != std::string::npos);
}

TEST_CASE("hostile: non-finite - huge texels are clamped so sums stay finite") {
  Image img(16, 8, glm::vec3(1e38f));
  img.at(0, 0) = glm::vec3(std::numeric_limits<float>::infinity());
  limits::sanitizeAndReport(img, "huge");
  for (const glm::vec3& p : img.pixels) CHECK(p == glm::vec3(limits::kMaxTexel));
  // After exposure too: +30 EV of the limit stays at the limit.
  const Environment env = makeEnvironment(img, 0, 30, "huge");
  for (const glm::vec3& p : env.map.levels[0].pixels) CHECK(p.x <= limits::kMaxTexel);
  const irradiance::MeanRadiance m = irradiance::meanRadiance(env);
  CHECK(std::isfinite(m.upper.x));
  CHECK(std::isfinite(m.lower.x));
}

TEST_CASE("hostile: non-finite - an environment below 8x4 is refused (2x1 made the hemisphere means NaN)") {
  CHECK(errorOf([] { makeEnvironment(Image(2, 1, glm::vec3(0.5f)), 0, 0, "tiny.exr"); }).find("at least 8x4") != std::string::npos);
  CHECK(errorOf([] { makeEnvironment(Image(8, 4, glm::vec3(0.5f)), 0, 0, "ok.exr"); }).empty());
  CHECK(errorOf([] { makeEnvironment(Image(8, 4), std::nanf(""), 0, "r.exr"); }).find("rotation") != std::string::npos);
}

TEST_CASE("hostile: unclear - the documented bounds of every parameter are accepted") {
  // -0.999 read from a file is the float -0.999f, below the double -0.999: it was refused.
  for (const Technique& t : techniques())
    for (const ParamSpec& s : t.params) {
      if (s.type != ParamType::Float && s.type != ParamType::Int) continue;
      for (double v : {s.min, s.max}) {
        const ParamValue pv = s.type == ParamType::Float ? ParamValue(float(v)) : ParamValue(int(v));
        CHECK_MESSAGE(s.check(pv).empty(), t.name, ".", s.name, " = ", v);
      }
      if (s.type == ParamType::Float) CHECK(!s.check(ParamValue(std::nanf(""))).empty());
    }
  CHECK(loadError({"params.wrap-lighting.c_wrap=-0.999"}).empty());
}

TEST_CASE("hostile: unclear - 64-bit integers are range-checked before narrowing") {
  CHECK(loadError({"params.sh-irradiance.order=4294967299"}).find("out of range") != std::string::npos);
  CHECK(loadError({"params.sh-irradiance.order=-4294967295"}).find("out of range") != std::string::npos);
  CHECK(loadError({"output.width=4294967304"}).find("out of range") != std::string::npos);
}

TEST_CASE("hostile: unclear - an error is one line and echoes at most a short piece of a value") {
  const std::string big(10 << 20, 'v');
  const std::string line = limits::oneLine("x.toml:3:8: technique.name = '" + big + "'\nsecond line\r\nthird");
  CHECK(line.find('\n') == std::string::npos);
  CHECK(line.size() < 700);
  CHECK(line.find("second line") != std::string::npos);
  CHECK(limits::echo(big).size() < 100);
  CHECK(limits::echo("a\nb") == "a?b");
}

TEST_CASE("hostile: partial - an output set is all or nothing") {
  const std::string dir = test::tmpDir("hostile-outputs");
  {
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("a.txt"), "a");
    test::writeFile(s.stage("img/b.txt"), "b");
    // Not committed (a later file failed): nothing new, not even the folder.
  }
  CHECK(!fs::exists(dir + "/out"));
  CHECK(fs::is_empty(dir));
  {
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("a.txt"), "a");
    test::writeFile(s.stage("img/b.txt"), "b");
    const auto done = s.commit();
    CHECK(done.size() == 2);
  }
  CHECK(fs::exists(dir + "/out/a.txt"));
  CHECK(fs::exists(dir + "/out/img/b.txt"));
  CHECK(std::distance(fs::directory_iterator(dir + "/out"), fs::directory_iterator()) == 2);  // no staging left
  // A target that is a folder: refused before anything moves, with a clear message.
  fs::create_directories(dir + "/out/c.txt");
  {
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("a.txt"), "new");
    const std::string e = errorOf([&] {
      test::writeFile(s.stage("c.txt"), "c");  // refused here, before the work that would fill it
      s.commit();
    });
    CHECK(e.find("is a folder") != std::string::npos);
  }
  std::ifstream a(dir + "/out/a.txt");
  std::string text;
  a >> text;
  CHECK(text == "a");
}

TEST_CASE("hostile: partial - SIGTERM while staging removes the staging folder") {
  const std::string dir = test::tmpDir("hostile-signal");
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    signal(SIGTERM, SIG_DFL);  // as in shadelab (doctest handles it in this process)
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("a.txt"), "a");
    test::writeFile(s.stage("sub/b.txt"), "b");
    raise(SIGTERM);
    _exit(0);  // not reached
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(fs::is_empty(dir));
}
