// Image files: every failure names the file; bad texels are counted and replaced by the rule.
#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/image.h"
#include "helpers.h"
#include "scene/environment.h"

using namespace shadelab;
using test::errorOf;

static std::string writeRawExr(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()));
  out->close();
  return path;
}

TEST_CASE("image: missing - corrupt - truncated and unsupported files name the file") {
  const std::string dir = test::tmpDir("image-errors");
  CHECK(errorOf([&] { readImage(dir + "/missing.exr"); }) == dir + "/missing.exr: no such file");

  const std::string corrupt = test::writeFile(dir + "/corrupt.exr", std::string(4096, '\x5a'));
  CHECK(errorOf([&] { readImage(corrupt); }).find(corrupt + ": ") == 0);

  std::ifstream in(test::mediaPath("world/city.exr"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = test::writeFile(dir + "/truncated.exr", bytes.substr(0, bytes.size() / 2));
  const std::string e = errorOf([&] { readImage(truncated); });
  CHECK(e.find(truncated + ": ") == 0);
  CHECK(!e.empty());

  const std::string text = test::writeFile(dir + "/notes.png", "this is not a PNG\n");
  CHECK(errorOf([&] { readImage(text); }).find(text + ": ") == 0);
  CHECK(errorOf([&] { readImage(dir); }).find("is a folder") != std::string::npos);
}

TEST_CASE("image: NaN - Inf and negative texels are counted and replaced by the documented rule") {
  const std::string dir = test::tmpDir("image-sanitize");
  const float inf = INFINITY, nan = NAN;
  const std::vector<float> rgb = {1, 2, 3, nan, 5, -inf, inf, -0.5f, 7, 4, 8, 9};  // 2x2
  Image img = readImage(writeRawExr(dir + "/bad.exr", 2, 2, rgb));
  CHECK(img.at(1, 0).x == 0.0f);   // NaN -> 0
  CHECK(img.at(1, 0).z == 0.0f);   // -Inf -> 0
  CHECK(img.at(0, 1).x == 4.0f);   // +Inf -> largest finite red
  CHECK(img.at(0, 1).y == 0.0f);   // negative -> 0
  CHECK(img.at(1, 1).x == 4.0f);
  Image again = img;
  const SanitizeReport r = sanitize(again);
  CHECK(r.total() == 0);  // already clean
  Image raw(2, 2);
  for (int i = 0; i < 4; ++i) raw.pixels[i] = glm::vec3(rgb[i * 3], rgb[i * 3 + 1], rgb[i * 3 + 2]);
  const SanitizeReport r2 = sanitize(raw);
  CHECK(r2.nan == 1);
  CHECK(r2.posInf == 1);
  CHECK(r2.negInf == 1);
  CHECK(r2.negative == 1);
}

// Whether any texel of any level is subnormal (above 0, below the least normal float).
static bool holdsSubnormals(const Texture2D& t, size_t levels = 99) {
  for (size_t k = 0; k < t.levels.size() && k < levels; ++k)
    for (const glm::vec3& p : t.levels[k].pixels)
      for (int c = 0; c < 3; ++c)
        if (p[c] != 0.0f && std::fpclassify(p[c]) == FP_SUBNORMAL) return true;
  return false;
}

TEST_CASE("image: subnormal texels are flushed to 0 as a map is read - and after an exposure") {
  const std::string dir = test::tmpDir("image-subnormal");
  const float least = std::numeric_limits<float>::min(), sub = least / 4;  // 2.9e-39: subnormal
  REQUIRE(std::fpclassify(sub) == FP_SUBNORMAL);
  // An environment map (8x4) of subnormal values, with one normal texel at the least normal float.
  std::vector<float> rgb(8 * 4 * 3, sub);
  rgb[0] = least, rgb[1] = 1e-40f, rgb[2] = 2.0f;
  const std::string path = writeRawExr(dir + "/subnormal.exr", 8, 4, rgb);
  const Environment env = loadEnvironment(path, 0, 0);
  CHECK(!holdsSubnormals(env.map, 1));  // level 0: its mip levels average the least normal float with 0s
  CHECK(env.map.levels[0].at(0, 0) == glm::vec3(least, 0.0f, 2.0f));  // the flush is to 0; a normal value stays
  CHECK(env.map.levels[0].at(5, 2) == glm::vec3(0.0f));
  Image raw(2, 1, glm::vec3(sub));
  CHECK(sanitize(raw).subnormal == 6);
  // An exposure that takes normal values below the least normal float: flushed too.
  const Environment dark = makeEnvironment(Image(8, 4, glm::vec3(1e-30f)), 0, -30, "dark");
  CHECK(!holdsSubnormals(dark.map));
  CHECK(dark.map.levels[0].at(3, 1) == glm::vec3(0.0f));
}

TEST_CASE("image: EXR round trip is exact - writers leave no half-written file") {
  const std::string dir = test::tmpDir("image-write");
  Image img(4, 2, glm::vec3(0.25f, 1000.0f, 3e-5f));
  writeExr(img, dir + "/a.exr");
  const Image back = readImage(dir + "/a.exr");
  CHECK(back.at(3, 1).y == 1000.0f);
  CHECK(back.at(0, 0).z == 3e-5f);
  writePng(img, dir + "/a.png", 0.0f, ToneMap::Aces);
  CHECK(readImage(dir + "/a.png").width == 4);
  // A target whose folder cannot exist: an error naming it, and nothing left behind.
  test::writeFile(dir + "/file", "x");
  CHECK(errorOf([&] { writeExr(img, dir + "/file/b.exr"); }).find(dir + "/file/b.exr: ") == 0);
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 3);
}

TEST_CASE("image: the display transform is monotonic - ends in [0 - 1] and maps 0 to 0") {
  for (ToneMap op : {ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Aces}) {
    float last = -1;
    for (float x : {0.0f, 0.01f, 0.1f, 0.5f, 1.0f, 4.0f, 100.0f, 33000.0f}) {
      const float y = displayTransform(glm::vec3(x), 0.0f, op).x;
      CHECK(y >= last);
      CHECK(y <= 1.0f);
      last = y;
    }
    CHECK(displayTransform(glm::vec3(0.0f), 0.0f, op).x == 0.0f);
  }
  CHECK(errorOf([] { parseToneMap("filmic"); }).find("unknown tone map 'filmic'") == 0);
}

TEST_CASE("environment: an equirectangular map must be 2:1") {
  const std::string dir = test::tmpDir("env-size");
  const std::string p = writeRawExr(dir + "/square.exr", 4, 4, std::vector<float>(48, 1.0f));
  CHECK(errorOf([&] { loadEnvironment(p, 0, 0); }) ==
        p + ": an equirectangular map must be twice as wide as high, this one is 4x4");
}

TEST_CASE("environment: the shipped maps load - sunrise keeps its 33 000-bright sun") {
  const Environment env = loadEnvironment(test::mediaPath("world/sunrise.exr"), 0, 0);
  float peak = 0;
  for (const glm::vec3& p : env.map.levels[0].pixels) peak = std::max(peak, p.x);
  CHECK(peak > 30000.0f);
  CHECK(env.map.maxLevel() == 10);
}
