#include "core/image.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <atomic>
#include <unistd.h>

#include "core/error.h"
#include "core/image_codec.h"
#include "core/limits.h"

namespace shadelab {
namespace fs = std::filesystem;

SanitizeReport sanitize(Image& img) {
  SanitizeReport rep;
  glm::vec3 maxFinite(0.0f);
  for (const glm::vec3& p : img.pixels)
    for (int c = 0; c < 3; ++c)
      if (std::isfinite(p[c])) maxFinite[c] = std::max(maxFinite[c], p[c]);
  for (glm::vec3& p : img.pixels) {
    for (int c = 0; c < 3; ++c) {
      float& v = p[c];
      if (std::isnan(v)) { ++rep.nan; v = 0.0f; }
      else if (std::isinf(v)) {
        if (v > 0) { ++rep.posInf; v = maxFinite[c]; } else { ++rep.negInf; v = 0.0f; }
      } else if (v < 0.0f) { ++rep.negative; v = 0.0f; }
      else if (v > 0.0f && v < std::numeric_limits<float>::min()) { ++rep.subnormal; v = 0.0f; }
    }
  }
  return rep;
}

void codec::Decoder::readAlpha(float*) { throw InternalError("readAlpha: this image has no alpha channel"); }

std::unique_ptr<codec::Decoder> codec::openDecoder(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  unsigned char m[10] = {};
  f.read(reinterpret_cast<char*>(m), sizeof m);
  const size_t got = size_t(f.gcount());
  auto starts = [&](const char* magic, size_t n) { return got >= n && std::memcmp(m, magic, n) == 0; };
  if (starts("\x76\x2f\x31\x01", 4)) return openExr(path);
  if (starts("\x89PNG\r\n\x1a\n", 8)) return openPng(path);
  if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return openHdr(path);
  if (starts("SLH1", 4) || starts("SLF1", 4)) return openPacked(path);
  return openOiio(path);  // TIFF, JPEG, OpenEXR's cousins...: OpenImageIO, loaded now
}

Image readImage(const std::string& path) {
  // A FIFO or a device (/dev/urandom) is refused before it is opened: it could block or never end.
  limits::checkInputFile(path, "an image");
  const std::unique_ptr<codec::Decoder> dec = codec::openDecoder(path);
  // The header is known here, before any pixel is allocated: the size limits apply now.
  const codec::Header& h = dec->header();
  if (h.width <= 0 || h.height <= 0 || h.channels <= 0) throw Error(path + ": image has no pixels");
  limits::checkImageSize(path, h.width, h.height, h.channels);
  if (h.depth > 1) throw Error(path + ": volume images are not supported");
  Image img(h.width, h.height);
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "Image pixels are packed float RGB");
  dec->readRgb(reinterpret_cast<float*>(img.pixels.data()));
  limits::sanitizeAndReport(img, path);
  return img;
}

ToneMap parseToneMap(const std::string& name) {
  if (name == "clamp") return ToneMap::Clamp;
  if (name == "reinhard") return ToneMap::Reinhard;
  if (name == "aces") return ToneMap::Aces;
  throw Error("unknown tone map '" + name + "' (known: clamp, reinhard, aces)");
}

const char* toneMapName(ToneMap t) {
  switch (t) {
    case ToneMap::Clamp: return "clamp";
    case ToneMap::Reinhard: return "reinhard";
    case ToneMap::Aces: return "aces";
  }
  return "?";
}

static float srgbEncode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// GLSL twin: glsl/common/display.glsl (the classroom app's views); keep the two in step.
glm::vec3 displayTransform(glm::vec3 x, float exposureEV, ToneMap op) {
  x = glm::max(x, glm::vec3(0.0f)) * std::exp2(exposureEV);
  switch (op) {
    case ToneMap::Clamp: break;
    case ToneMap::Reinhard: x = x / (1.0f + x); break;
    case ToneMap::Aces:  // Narkowicz 2015, "ACES Filmic Tone Mapping Curve" (fit of the RRT+ODT)
      x = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
      break;
  }
  return {srgbEncode(x.r), srgbEncode(x.g), srgbEncode(x.b)};
}

static std::string lowerExtension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

// Writes through "<dir>/.<name>.partial.<ext>" then renames: no half-written file on failure.
// `encode` writes the whole file at the path it is given.
static void writeAtomically(const std::string& path, const std::function<void(const std::string&)>& encode) {
  fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(path + ": cannot create folder " + target.parent_path().string() + " (" + ec.message() + ")");
  }
  std::error_code dirEc;
  if (fs::is_directory(target, dirEc)) throw Error(path + ": is a folder; give a file name");
  limits::checkOutputFile(path);  // a device, FIFO or link is never replaced
  // Unique per process and call: concurrent writers of one path never share a temporary.
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += target.stem().string();
  name += ".partial." + std::to_string(getpid()) + "." + std::to_string(counter++) + target.extension().string();
  fs::path tmp = target.parent_path() / name;
  try {
    encode(tmp.string());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot move the finished file into place (" + ec.message() + ")");
  }
}

void writeExr(const Image& img, const std::string& path) {
  const float* rgb = reinterpret_cast<const float*>(img.pixels.data());
  writeAtomically(path, [&](const std::string& file) {
    const std::string ext = lowerExtension(path);
    if (ext == ".exr") codec::writeExrRgb(file, path, img.width, img.height, rgb);
    else if (ext == ".slh" || ext == ".slf") codec::writePackedRgb(file, path, img.width, img.height, rgb, ext == ".slh");
    else codec::writeOiio(file, path, img.width, img.height, true, rgb);
  });
}

static void writeBytes(const Image& img, const std::string& path, auto&& toDisplay) {
  auto code = [](float c) { return (unsigned char)std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f); };
  auto fill = [&](int y, uint8_t* row) {
    for (int x = 0; x < img.width; ++x) {
      const glm::vec3 d = toDisplay(img.at(x, y));
      for (int c = 0; c < 3; ++c) row[x * 3 + c] = code(d[c]);
    }
  };
  writeAtomically(path, [&](const std::string& file) {
    if (lowerExtension(path) == ".png") {
      codec::writePngRgb8(file, path, img.width, img.height, fill);  // a row at a time
      return;
    }
    std::vector<unsigned char> bytes(img.pixels.size() * 3);
    for (int y = 0; y < img.height; ++y) fill(y, bytes.data() + size_t(y) * img.width * 3);
    codec::writeOiio(file, path, img.width, img.height, false, bytes.data());
  });
}

void writePng(const Image& img, const std::string& path, float exposureEV, ToneMap op) {
  writeBytes(img, path, [&](glm::vec3 p) { return displayTransform(p, exposureEV, op); });
}

void writePngDisplay(const Image& img, const std::string& path) {
  writeBytes(img, path, [](glm::vec3 p) { return p; });
}

}  // namespace shadelab
