// Float RGB images and their files: EXR, PNG and HDR by light decoders, any other format OpenImageIO
// knows through its plug-in (core/image_codec.h); writing linear
// EXR and display PNG. Every failure names the file.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace shadelab {

struct Image {
  int width = 0, height = 0;
  std::vector<glm::vec3> pixels;  // row-major, row 0 = top

  Image() = default;
  Image(int w, int h, glm::vec3 fill = glm::vec3(0.0f)) : width(w), height(h), pixels(size_t(w) * h, fill) {}
  glm::vec3& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  const glm::vec3& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
  bool empty() const { return pixels.empty(); }
};

// What sanitize() found and replaced.
struct SanitizeReport {
  size_t nan = 0, posInf = 0, negInf = 0, negative = 0, subnormal = 0;
  size_t total() const { return nan + posInf + negInf + negative + subnormal; }
};

// The documented rule for bad texels: NaN, -Inf and negative values become 0; +Inf becomes the
// largest finite value of that channel in the image (so a clipped sun stays the brightest texel);
// subnormal values (above 0, below FLT_MIN = 1.2e-38) become 0: every filter over them ran at
// the speed of subnormal arithmetic (glossy-cube's chain on such a map took 13 s of CPU, not 7),
// for radiance no display or sum can tell from 0.
SanitizeReport sanitize(Image& img);

// Reads an image as linear float RGB (grey is replicated, alpha dropped). Throws Error naming the
// file when it is missing, unreadable, truncated or of an unsupported format. Bad texels are
// sanitized and, when there were any, reported in one line on stderr.
Image readImage(const std::string& path);

// Display transform applied to both paths' output before 8-bit files: exposure (EV), tone map,
// then the sRGB transfer function.
enum class ToneMap { Clamp, Reinhard, Aces };
ToneMap parseToneMap(const std::string& name);  // throws Error for an unknown name
const char* toneMapName(ToneMap t);
glm::vec3 displayTransform(glm::vec3 linear, float exposureEV, ToneMap op);

// Writers go through a temporary file in the same folder and rename, so a failure never leaves
// a half-written image. Throw Error naming the file.
void writeExr(const Image& img, const std::string& path);
void writePng(const Image& img, const std::string& path, float exposureEV, ToneMap op);
// 8-bit sRGB image written as is (for false-colour maps already in display space).
void writePngDisplay(const Image& img, const std::string& path);

}  // namespace shadelab
