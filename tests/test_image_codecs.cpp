// The image paths behind readImage and the writers: OpenEXR, libpng and stb_image (HDR) linked,
// every other format through the OpenImageIO plug-in. Files are written here with OpenImageIO
// itself (the tests link it), so each decoder is checked against an independent writer.
#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/image.h"
#include "helpers.h"
#include "core/paths.h"

using namespace shadelab;
using test::errorOf;

namespace {

template <class T>
std::string writeWithOiio(const std::string& path, int w, int h, int nc, OIIO::TypeDesc type, const std::vector<T>& data) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(w, h, nc, type)));
  REQUIRE(out->write_image(type, data.data()));
  out->close();
  return path;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("image codecs: EXR grey (Y) and RGBA - PNG 8 and 16 bit - HDR - TIFF through the plug-in") {
  const std::string dir = test::tmpDir("image-codecs");
  // Grey EXR: replicated; RGBA: alpha dropped.
  const Image grey = readImage(writeWithOiio(dir + "/grey.exr", 2, 1, 1, OIIO::TypeDesc::FLOAT, std::vector<float>{0.5f, 7.0f}));
  CHECK(grey.at(1, 0) == glm::vec3(7.0f));
  const Image rgba = readImage(writeWithOiio(dir + "/rgba.exr", 1, 1, 4, OIIO::TypeDesc::FLOAT, std::vector<float>{1, 2, 3, 0.5f}));
  CHECK(rgba.at(0, 0) == glm::vec3(1, 2, 3));
  // PNG: OpenImageIO's file (sRGB) linearised; every chunk's rule is in test_colour_formats.cpp.
  auto linear = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  const Image p8 = readImage(writeWithOiio(dir + "/p8.png", 2, 1, 3, OIIO::TypeDesc::UINT8, std::vector<uint8_t>{0, 51, 255, 10, 20, 30}));
  CHECK(p8.at(0, 0).y == doctest::Approx(linear(0.2f)));
  CHECK(p8.at(1, 0).z == doctest::Approx(linear(30 / 255.0f)));
  const Image p16 = readImage(writeWithOiio(dir + "/p16.png", 1, 1, 3, OIIO::TypeDesc::UINT16, std::vector<uint16_t>{0, 1000, 65535}));
  CHECK(p16.at(0, 0).y == doctest::Approx(linear(1000 / 65535.0f)).epsilon(1e-6));
  CHECK(p16.at(0, 0).z == 1.0f);
  // Radiance HDR (RGBE: 8-bit mantissas, ~1% steps).
  const Image hdr = readImage(writeWithOiio(dir + "/sky.hdr", 2, 1, 3, OIIO::TypeDesc::FLOAT, std::vector<float>{0.5f, 100.0f, 3.0f, 1, 1, 1}));
  CHECK(hdr.at(0, 0).y == doctest::Approx(100.0f).epsilon(0.01));
  CHECK(hdr.at(1, 0).x == doctest::Approx(1.0f).epsilon(0.01));
  // TIFF: OpenImageIO, from the plug-in.
  const Image tif = readImage(writeWithOiio(dir + "/t.tif", 1, 1, 3, OIIO::TypeDesc::FLOAT, std::vector<float>{0.25f, 8, 1e-3f}));
  CHECK(tif.at(0, 0) == glm::vec3(0.25f, 8, 1e-3f));
  // The format comes from the bytes: an EXR named .png still reads.
  std::filesystem::copy_file(dir + "/rgba.exr", dir + "/misnamed.png");
  CHECK(readImage(dir + "/misnamed.png").at(0, 0) == glm::vec3(1, 2, 3));
}

TEST_CASE("image codecs: truncated PNG and HDR - and writes through the plug-in - name the file") {
  const std::string dir = test::tmpDir("image-codecs-bad");
  Image img(64, 32, glm::vec3(0.3f, 2.0f, 0.0f));
  for (int i = 0; i < 64; ++i) img.at(i, i / 2) = glm::vec3(float(i));
  writePng(img, dir + "/a.png", 0.0f, ToneMap::Clamp);
  const std::string png = fileBytes(dir + "/a.png");
  const std::string cut = test::writeFile(dir + "/cut.png", png.substr(0, png.size() / 2));
  CHECK(errorOf([&] { readImage(cut); }).find(cut + ": ") == 0);
  const std::string flipped = png.substr(0, png.size() / 2) + char(png[png.size() / 2] ^ 0x55) + png.substr(png.size() / 2 + 1);
  const std::string bad = test::writeFile(dir + "/crc.png", flipped);
  CHECK(errorOf([&] { readImage(bad); }).find(bad + ": ") == 0);
  const std::string hdrHeader = test::writeFile(dir + "/h.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 8\n");
  CHECK(errorOf([&] { readImage(hdrHeader); }).find(hdrHeader + ": ") == 0);
  // Any other extension: OpenImageIO writes it, through the same temporary file and rename.
  writeExr(img, dir + "/linear.tif");
  CHECK(readImage(dir + "/linear.tif").at(10, 5) == glm::vec3(10.0f));
  CHECK(errorOf([&] { writeExr(img, dir + "/x.nosuchformat"); }).find(dir + "/x.nosuchformat: ") == 0);
  CHECK(!std::filesystem::exists(dir + "/.x.partial.nosuchformat"));
}

TEST_CASE("image codecs: packed half and float (the browser build's maps) - round trip - truncated - out of range") {
  const std::string dir = test::tmpDir("image-packed");
  Image img(3, 2);
  for (int i = 0; i < 6; ++i) img.pixels[size_t(i)] = glm::vec3(0.25f * i, 1000.0f + i, 1.0f / (i + 1));
  writeExr(img, dir + "/a.slf");
  writeExr(img, dir + "/a.slh");
  const Image f = readImage(dir + "/a.slf"), h = readImage(dir + "/a.slh");
  REQUIRE(f.width == 3);
  REQUIRE(h.height == 2);
  for (size_t i = 0; i < 6; ++i)
    for (int c = 0; c < 3; ++c) {
      CHECK(f.pixels[i][c] == img.pixels[i][c]);                                              // exact
      CHECK(std::fabs(h.pixels[i][c] - img.pixels[i][c]) <= img.pixels[i][c] * 0x1p-11f);  // half: 11 bits
    }
  // Half-float EXR texels pack losslessly (the shipped maps are half floats).
  const Image city = readImage(shadelab::dataDir() + "/media/world/studio.exr");
  writeExr(city, dir + "/studio.slh");
  const Image packed = readImage(dir + "/studio.slh");
  CHECK(packed.pixels == city.pixels);
  const std::string bytes = fileBytes(dir + "/a.slh");
  std::ofstream(dir + "/short.slh", std::ios::binary) << bytes.substr(0, bytes.size() - 2);
  CHECK(errorOf([&] { readImage(dir + "/short.slh"); }).find("short.slh: truncated packed image") != std::string::npos);
  std::ofstream(dir + "/head.slh", std::ios::binary) << bytes.substr(0, 9);
  CHECK(errorOf([&] { readImage(dir + "/head.slh"); }).find("head.slh: truncated packed image header") != std::string::npos);
  Image big(1, 1);
  big.pixels[0] = glm::vec3(1e6f);
  CHECK(errorOf([&] { writeExr(big, dir + "/big.slh"); }).find("exceeds the half-float range") != std::string::npos);
}
