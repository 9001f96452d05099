// The lab's packed float images: what the browser build (app/web) loads instead of OpenEXR.
// A 16-byte header, then the RGB texels row by row from the top, little-endian:
//   "SLH1" (IEEE half floats) or "SLF1" (32-bit floats), uint32 width, height, channels (3).
// Half floats because the shipped maps are half-float EXRs: packing them loses nothing (RGBE
// would round every texel to 8 mantissa bits, 0.4%), unlike EXR it needs no decoder in the page,
// and the web server's gzip takes what the EXR's own compression would have.
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "core/error.h"
#include "core/image_codec.h"

namespace shadelab::codec {
namespace {

constexpr size_t kHeaderBytes = 16;

uint32_t le32(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

class PackedDecoder final : public Decoder {
 public:
  explicit PackedDecoder(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    unsigned char h[kHeaderBytes] = {};
    in_.read(reinterpret_cast<char*>(h), kHeaderBytes);
    if (!in_ || in_.gcount() != std::streamsize(kHeaderBytes)) throw Error(path + ": truncated packed image header");
    half_ = std::memcmp(h, "SLH1", 4) == 0;
    if (!half_ && std::memcmp(h, "SLF1", 4) != 0) throw Error(path + ": not a packed image (SLH1/SLF1)");
    header_.width = int(std::min<uint32_t>(le32(h + 4), 1u << 30));
    header_.height = int(std::min<uint32_t>(le32(h + 8), 1u << 30));
    header_.channels = int(std::min<uint32_t>(le32(h + 12), 1u << 30));
    header_.floatSamples = true;
    if (header_.channels != 3) throw Error(path + ": packed image with " + std::to_string(header_.channels) + " channels (expected 3)");
  }
  void readRgb(float* rgb) override {
    const size_t n = size_t(header_.width) * size_t(header_.height) * 3, bytes = n * (half_ ? 2 : 4);
    std::vector<unsigned char> raw(bytes);
    in_.read(reinterpret_cast<char*>(raw.data()), std::streamsize(bytes));
    if (size_t(in_.gcount()) != bytes)
      throw Error(path_ + ": truncated packed image (" + std::to_string(in_.gcount()) + " of " + std::to_string(bytes) + " bytes)");
    for (size_t i = 0; i < n; ++i) {
      const unsigned char* p = &raw[i * (half_ ? 2 : 4)];
      if (half_) rgb[i] = glm::unpackHalf1x16(uint16_t(p[0] | p[1] << 8));
      else {
        const uint32_t u = le32(p);
        std::memcpy(&rgb[i], &u, 4);
      }
    }
  }
 private:
  std::string path_;
  std::ifstream in_;
  bool half_ = true;
};

}  // namespace

std::unique_ptr<Decoder> openPacked(const std::string& path) { return std::make_unique<PackedDecoder>(path); }

void writePackedRgb(const std::string& file, const std::string& name, int w, int h, const float* rgb, bool half) {
  std::vector<unsigned char> out(kHeaderBytes);
  std::memcpy(out.data(), half ? "SLH1" : "SLF1", 4);
  auto put32 = [&](size_t at, uint32_t v) { for (int b = 0; b < 4; ++b) out[at + b] = (unsigned char)(v >> (8 * b)); };
  put32(4, uint32_t(w)), put32(8, uint32_t(h)), put32(12, 3);
  const size_t n = size_t(w) * size_t(h) * 3;
  for (size_t i = 0; i < n; ++i) {
    if (half && std::isfinite(rgb[i]) && std::fabs(rgb[i]) > 65504.0f)
      throw Error(name + ": texel " + std::to_string(rgb[i]) + " exceeds the half-float range");
    uint32_t u = 0;
    if (half) u = glm::packHalf1x16(rgb[i]);
    else std::memcpy(&u, &rgb[i], 4);
    for (int b = 0; b < (half ? 2 : 4); ++b) out.push_back((unsigned char)(u >> (8 * b)));
  }
  std::ofstream f(file, std::ios::binary);
  f.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
  if (!f) throw Error(name + ": cannot write the packed image");
}

}  // namespace shadelab::codec
