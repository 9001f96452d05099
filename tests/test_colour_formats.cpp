// What a PNG's colour chunks make of its samples (core/image_png.cpp states the rule), one test
// a chunk, and Radiance files in every orientation and with CRLF headers. The PNGs are built
// chunk by chunk here (zlib, CRC), so each chunk is exactly what the test says.
#include <doctest/doctest.h>

#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "helpers.h"

using namespace shadelab;
using test::errorOf;

namespace {

std::string be32(uint32_t v) {
  return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
}

std::string chunk(const std::string& type, const std::string& data) {
  const std::string td = type + data;
  const uint32_t crc = uint32_t(crc32(0, reinterpret_cast<const Bytef*>(td.data()), uInt(td.size())));
  return be32(uint32_t(data.size())) + td + be32(crc);
}

std::string zlibbed(const std::string& raw) {
  uLongf n = compressBound(uLong(raw.size()));
  std::string out(n, '\0');
  REQUIRE(compress(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size())) == Z_OK);
  out.resize(n);
  return out;
}

// A 1x1 RGB PNG of the given sample (8 or 16 bits, every channel) with `extra` chunks before IDAT.
std::string png(uint16_t sample, int depth, const std::string& extra) {
  const std::string ihdr = be32(1) + be32(1) + char(depth) + char(2) + char(0) + char(0) + char(0);
  std::string row(1, '\0');  // filter: none
  for (int c = 0; c < 3; ++c) {
    if (depth == 16) row += char(sample >> 8);
    row += char(sample & 0xff);
  }
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + extra + chunk("IDAT", zlibbed(row)) + chunk("IEND", "");
}

std::string gama(double g) { return chunk("gAMA", be32(uint32_t(std::lround(g * 100000)))); }
std::string srgbChunk() { return chunk("sRGB", std::string(1, '\0')); }
std::string chrm(double wx, double wy, double rx, double ry, double gx, double gy, double bx, double by) {
  std::string d;
  for (double v : {wx, wy, rx, ry, gx, gy, bx, by}) d += be32(uint32_t(std::lround(v * 100000)));
  return chunk("cHRM", d);
}
// A small well-formed ICC v2 display profile (the header and one private tag of 64 bytes that
// do not compress: libpng reads 81 bytes for the name before the data, so a shorter chunk is
// "too short" and dropped); its name is what the lab reads.
std::string iccp(const std::string& name) {
  std::string p(208, '\0');
  auto put = [&](size_t at, const std::string& s) { p.replace(at, s.size(), s); };
  put(0, be32(208));
  put(8, be32(0x02100000));
  put(12, "mntr");
  put(16, "RGB ");
  put(20, "XYZ ");
  put(36, "acsp");
  put(68, be32(0x0000F6D6) + be32(0x00010000) + be32(0x0000D32D));  // D50
  put(128, be32(1) + "zzzz" + be32(144) + be32(64));
  uint32_t x = 12345;
  for (size_t i = 144; i < 208; ++i) p[i] = char((x = x * 1103515245u + 12345u) >> 24);
  return chunk("iCCP", name + std::string(1, '\0') + std::string(1, '\0') + zlibbed(p));
}

float srgbDecode(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

float readOne(const std::string& dir, const std::string& name, const std::string& bytes) {
  const Image img = readImage(test::writeFile(dir + "/" + name, bytes));
  REQUIRE(img.width == 1);
  CHECK(img.at(0, 0).x == img.at(0, 0).z);
  return img.at(0, 0).y;
}

}  // namespace

TEST_CASE("PNG colour: untagged and sRGB are sRGB-decoded - gAMA 1.0 read as stored - gAMA 1/2.2 a 2.2 power") {
  const std::string dir = test::tmpDir("png-colour");
  const float stored = 128 / 255.0f;
  CHECK(readOne(dir, "none.png", png(128, 8, "")) == doctest::Approx(srgbDecode(stored)).epsilon(1e-6));
  CHECK(readOne(dir, "srgb.png", png(128, 8, srgbChunk())) == doctest::Approx(srgbDecode(stored)).epsilon(1e-6));
  // The example: gamma 1.0 (linear data) was read brightened, 0.502 stored as 0.729.
  CHECK(readOne(dir, "linear.png", png(128, 8, gama(1.0))) == doctest::Approx(stored).epsilon(1e-6));
  CHECK(readOne(dir, "g22.png", png(128, 8, gama(1 / 2.2))) == doctest::Approx(std::pow(stored, 1 / 0.45455)).epsilon(1e-5));
  // sRGB overrides gAMA (the PNG specification): a file with both is sRGB.
  CHECK(readOne(dir, "both.png", png(128, 8, gama(1.0) + srgbChunk())) == doctest::Approx(srgbDecode(stored)).epsilon(1e-6));
  // 16 bits: the same rules, at 16-bit precision.
  CHECK(readOne(dir, "l16.png", png(40000, 16, gama(1.0))) == doctest::Approx(40000 / 65535.0f).epsilon(1e-6));
  CHECK(readOne(dir, "s16.png", png(40000, 16, "")) == doctest::Approx(srgbDecode(40000 / 65535.0f)).epsilon(1e-6));
  // A gamma no real file means is refused, naming the chunk.
  const std::string odd = test::writeFile(dir + "/odd.png", png(128, 8, gama(0.01)));
  CHECK(errorOf([&] { readImage(odd); }).find(odd + ": its gAMA chunk gives gamma 0.01") == 0);
}

TEST_CASE("PNG colour: cHRM with sRGB's primaries is read - other primaries are refused naming the chunk") {
  const std::string dir = test::tmpDir("png-chrm");
  const float stored = 200 / 255.0f;
  CHECK(readOne(dir, "c709.png", png(200, 8, gama(1.0) + chrm(0.3127, 0.3290, 0.64, 0.33, 0.30, 0.60, 0.15, 0.06))) ==
        doctest::Approx(stored).epsilon(1e-6));
  // Display P3's primaries: no gamut is converted, so the file is refused rather than misread.
  const std::string p3 = test::writeFile(dir + "/p3.png", png(200, 8, gama(1.0) + chrm(0.3127, 0.3290, 0.680, 0.320, 0.265, 0.690, 0.150, 0.060)));
  CHECK(errorOf([&] { readImage(p3); }).find(p3 + ": its cHRM chunk gives primaries R (0.680, 0.320)") == 0);
}

TEST_CASE("PNG colour: an iCCP sRGB profile is sRGB - any other profile is refused naming it") {
  const std::string dir = test::tmpDir("png-iccp");
  const float stored = 77 / 255.0f;
  CHECK(readOne(dir, "srgb-icc.png", png(77, 8, iccp("sRGB built-in"))) == doctest::Approx(srgbDecode(stored)).epsilon(1e-6));
  const std::string p3 = test::writeFile(dir + "/p3-icc.png", png(77, 8, iccp("Display P3")));
  CHECK(errorOf([&] { readImage(p3); }).find(p3 + ": its iCCP chunk holds an ICC profile ('Display P3')") == 0);
}

TEST_CASE("PNG colour: what the lab writes reads back as the linear display values it encoded") {
  const std::string dir = test::tmpDir("png-roundtrip");
  Image img(4, 1);
  for (int i = 0; i < 4; ++i) img.pixels[size_t(i)] = glm::vec3(0.05f + 0.3f * i);
  writePng(img, dir + "/a.png", 0.0f, ToneMap::Clamp);  // sRGB-encoded, with the sRGB chunk
  const Image back = readImage(dir + "/a.png");
  for (int i = 0; i < 4; ++i) CHECK(back.pixels[size_t(i)].y == doctest::Approx(std::min(1.0f, img.pixels[size_t(i)].y)).epsilon(0.02));
}

namespace {

// A flat (uncompressed) RGBE file: pixel k of the file is k + 1 in every channel (E = 136).
std::string rgbe(const std::string& header, const std::string& resolution, int pixels, const std::string& eol = "\n") {
  std::string s = header + eol + "FORMAT=32-bit_rle_rgbe" + eol + eol + resolution + eol;
  for (int k = 0; k < pixels; ++k) s += std::string{char(k + 1), char(k + 1), char(k + 1), char(136)};
  return s;
}

std::vector<float> values(const Image& img) {
  std::vector<float> v;
  for (const glm::vec3& p : img.pixels) v.push_back(p.x);
  return v;
}

}  // namespace

TEST_CASE("Radiance HDR: all eight orientations put the scanlines in place - CRLF headers read") {
  const std::string dir = test::tmpDir("hdr-orient");
  auto read = [&](const std::string& name, const std::string& bytes) { return readImage(test::writeFile(dir + "/" + name, bytes)); };
  // 3 wide, 2 high; the file's pixels are 1..6 in file order.
  const Image std_ = read("a.hdr", rgbe("#?RADIANCE", "-Y 2 +X 3", 6));
  CHECK(values(std_) == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(values(read("b.hdr", rgbe("#?RADIANCE", "+Y 2 +X 3", 6))) == std::vector<float>{4, 5, 6, 1, 2, 3});  // bottom row first
  CHECK(values(read("c.hdr", rgbe("#?RADIANCE", "-Y 2 -X 3", 6))) == std::vector<float>{3, 2, 1, 6, 5, 4});  // right to left
  CHECK(values(read("d.hdr", rgbe("#?RADIANCE", "+Y 2 -X 3", 6))) == std::vector<float>{6, 5, 4, 3, 2, 1});
  // Column-major: each scanline is a column.
  const Image xm = read("e.hdr", rgbe("#?RADIANCE", "+X 3 -Y 2", 6));
  REQUIRE(xm.width == 3);
  REQUIRE(xm.height == 2);
  CHECK(values(xm) == std::vector<float>{1, 3, 5, 2, 4, 6});
  CHECK(values(read("f.hdr", rgbe("#?RADIANCE", "-X 3 -Y 2", 6))) == std::vector<float>{5, 3, 1, 6, 4, 2});
  CHECK(values(read("g.hdr", rgbe("#?RADIANCE", "+X 3 +Y 2", 6))) == std::vector<float>{2, 4, 6, 1, 3, 5});
  CHECK(values(read("h.hdr", rgbe("#?RADIANCE", "-X 3 +Y 2", 6))) == std::vector<float>{6, 4, 2, 5, 3, 1});
  // CRLF line ends, and the older #?RGBE signature.
  CHECK(values(read("crlf.hdr", rgbe("#?RADIANCE", "-Y 2 +X 3", 6, "\r\n"))) == std::vector<float>{1, 2, 3, 4, 5, 6});
  CHECK(values(read("rgbe.hdr", rgbe("#?RGBE", "+Y 2 +X 3", 6, "\r\n"))) == std::vector<float>{4, 5, 6, 1, 2, 3});
  // Bad resolution lines and formats name the file and what is wrong.
  const std::string bad = test::writeFile(dir + "/bad.hdr", rgbe("#?RADIANCE", "-Y 2 -Y 3", 6));
  CHECK(errorOf([&] { readImage(bad); }).find(bad + ": cannot read as a Radiance HDR image (resolution line") == 0);
  const std::string xyz = test::writeFile(dir + "/xyz.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\1\1\1\x88");
  CHECK(errorOf([&] { readImage(xyz); }).find("only 32-bit_rle_rgbe") != std::string::npos);
  const std::string cut = test::writeFile(dir + "/cut.hdr", rgbe("#?RADIANCE", "+X 3 -Y 2", 6).substr(0, 40));
  CHECK(errorOf([&] { readImage(cut); }).find(cut + ": ") == 0);
  // An RLE scanline cut short (found by fuzz_image: stb read zeros as runs of 0, for ever).
  const std::string rle = test::writeFile(dir + "/rle-cut.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n"
                                                                            "\x02\x02\x00\x08\x88\x19\x88\x80", 53));
  const std::string e = errorOf([&] { readImage(rle); });
  CHECK(e.find(rle + ": ") == 0);
  CHECK(e.find("truncated") != std::string::npos);
}
