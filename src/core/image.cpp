#include "core/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <atomic>
#include <unistd.h>

#include "core/error.h"
#include "core/limits.h"

namespace shadelab {
namespace fs = std::filesystem;
using OIIO::ImageInput;
using OIIO::ImageOutput;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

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
    }
  }
  return rep;
}

Image readImage(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a folder, not an image");
  auto in = ImageInput::open(path);
  if (!in) {
    std::string why = OIIO::geterror();
    throw Error(path + ": cannot read as an image (" + (why.empty() ? "unknown or unsupported format" : why) + ")");
  }
  const ImageSpec& spec = in->spec();
  limits::checkImageSize(path, spec.width, spec.height, spec.nchannels);  // before any pixel is read
  if (spec.depth > 1) throw Error(path + ": volume images are not supported");
  const int nc = spec.nchannels;
  std::vector<float> buf(size_t(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, TypeDesc::FLOAT, buf.data())) {
    std::string why = in->geterror();
    throw Error(path + ": corrupt or truncated image data (" + (why.empty() ? "read failed" : why) + ")");
  }
  in->close();
  Image img(spec.width, spec.height);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const float* s = &buf[i * nc];
    img.pixels[i] = nc >= 3 ? glm::vec3(s[0], s[1], s[2]) : glm::vec3(s[0]);
  }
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

// Writes through "<dir>/.<name>.partial.<ext>" then renames: no half-written file on failure.
static void writeAtomically(const std::string& path, const ImageSpec& spec, const void* data) {
  fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw Error(path + ": cannot create folder " + target.parent_path().string() + " (" + ec.message() + ")");
  }
  std::error_code dirEc;
  if (fs::is_directory(target, dirEc)) throw Error(path + ": is a folder; give a file name");
  // Unique per process and call: concurrent writers of one path never share a temporary.
  static std::atomic<unsigned> counter{0};
  fs::path tmp = target.parent_path() / ("." + target.stem().string() + ".partial." + std::to_string(getpid()) + "." +
                                         std::to_string(counter++) + target.extension().string());
  auto out = ImageOutput::create(path);
  if (!out) throw Error(path + ": no writer for this file type (" + OIIO::geterror() + ")");
  bool ok = out->open(tmp.string(), spec) && out->write_image(spec.format, data) && out->close();
  if (!ok) {
    std::string why = out->geterror();
    std::error_code ec;
    fs::remove(tmp, ec);
    throw Error(path + ": cannot write (" + why + ")");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot move the finished file into place (" + ec.message() + ")");
  }
}

void writeExr(const Image& img, const std::string& path) {
  ImageSpec spec(img.width, img.height, 3, TypeDesc::FLOAT);
  spec.attribute("compression", "zip");
  writeAtomically(path, spec, img.pixels.data());
}

static void writeBytes(const Image& img, const std::string& path, auto&& toDisplay) {
  std::vector<unsigned char> bytes(img.pixels.size() * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    glm::vec3 d = toDisplay(img.pixels[i]);
    for (int c = 0; c < 3; ++c) bytes[i * 3 + c] = (unsigned char)std::lround(std::clamp(d[c], 0.0f, 1.0f) * 255.0f);
  }
  ImageSpec spec(img.width, img.height, 3, TypeDesc::UINT8);
  writeAtomically(path, spec, bytes.data());
}

void writePng(const Image& img, const std::string& path, float exposureEV, ToneMap op) {
  writeBytes(img, path, [&](glm::vec3 p) { return displayTransform(p, exposureEV, op); });
}

void writePngDisplay(const Image& img, const std::string& path) {
  writeBytes(img, path, [](glm::vec3 p) { return p; });
}

}  // namespace shadelab
