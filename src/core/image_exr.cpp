// OpenEXR files through OpenEXR itself (libOpenEXR, ~10 small libraries) rather than OpenImageIO.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/image_codec.h"

namespace shadelab::codec {
namespace {

// OpenEXR decompresses its chunks (16 scanlines each with ZIP) on a thread pool: one thread per
// core, made on the first EXR read or write.
void useAllCores() {
  static std::once_flag once;
  std::call_once(once, [] { Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency()))); });
}

class ExrDecoder final : public Decoder {
 public:
  explicit ExrDecoder(const std::string& path) : path_(path) {
    useAllCores();
    try {
      file_ = std::make_unique<Imf::InputFile>(path.c_str());
      const Imath::Box2i dw = file_->header().dataWindow();
      header_.width = dw.max.x - dw.min.x + 1;
      header_.height = dw.max.y - dw.min.y + 1;
      const Imf::ChannelList& ch = file_->header().channels();
      for (auto it = ch.begin(); it != ch.end(); ++it) ++header_.channels;
      header_.floatSamples = true;  // half, float (or uint, read as float: rare in radiance files)
      header_.alpha = ch.findChannel("A") != nullptr;
      // R, G, B when there; else Y (grey); else the first channel, as grey.
      if (ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B")) names_ = {"R", "G", "B"};
      else if (ch.findChannel("Y")) names_ = {"Y"};
      else if (ch.begin() != ch.end()) names_ = {ch.begin().name()};
    } catch (const std::exception& e) {
      throw Error(path + ": cannot read as an OpenEXR image (" + e.what() + ")");
    }
  }

  void readRgb(float* rgb) override {
    if (names_.empty()) throw Error(path_ + ": OpenEXR image has no channels");
    const Imath::Box2i dw = file_->header().dataWindow();
    const size_t w = size_t(header_.width);
    // The slices address the data window's origin: OpenEXR adds x and y itself.
    char* origin = reinterpret_cast<char*>(rgb) - (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * ptrdiff_t(w)) * 3 * sizeof(float);
    try {
      Imf::FrameBuffer fb;
      for (size_t c = 0; c < names_.size(); ++c)
        fb.insert(names_[c], Imf::Slice(Imf::FLOAT, origin + c * sizeof(float), 3 * sizeof(float), 3 * sizeof(float) * w, 1, 1, 0.0));
      file_->setFrameBuffer(fb);
      file_->readPixels(dw.min.y, dw.max.y);
    } catch (const std::exception& e) {
      throw Error(path_ + ": corrupt or truncated image data (" + e.what() + ")");
    }
    if (names_.size() == 1) {
      const size_t n = w * size_t(header_.height);
      for (size_t i = 0; i < n; ++i) rgb[i * 3 + 1] = rgb[i * 3 + 2] = rgb[i * 3];
    }
  }

  void readAlpha(float* a) override {
    if (!header_.alpha) Decoder::readAlpha(a);
    const Imath::Box2i dw = file_->header().dataWindow();
    const size_t w = size_t(header_.width);
    char* origin = reinterpret_cast<char*>(a) - (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * ptrdiff_t(w)) * sizeof(float);
    try {
      Imf::FrameBuffer fb;
      fb.insert("A", Imf::Slice(Imf::FLOAT, origin, sizeof(float), sizeof(float) * w, 1, 1, 1.0));
      file_->setFrameBuffer(fb);
      file_->readPixels(dw.min.y, dw.max.y);
    } catch (const std::exception& e) {
      throw Error(path_ + ": corrupt or truncated alpha (" + e.what() + ")");
    }
  }

 private:
  std::string path_;
  std::unique_ptr<Imf::InputFile> file_;
  std::vector<std::string> names_;
};

}  // namespace

std::unique_ptr<Decoder> openExr(const std::string& path) { return std::make_unique<ExrDecoder>(path); }

void writeExrRgb(const std::string& file, const std::string& name, int w, int h, const float* rgb) {
  useAllCores();
  try {
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    // zlib's fastest level rather than OpenEXR's default 6: float radiance hardly compresses at
    // either (a 640x360 frame: 0.06% more bytes), for about 10% less CPU a write; lossless
    // either way, so the pixels are the same.
    header.zipCompressionLevel() = 1;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile out(file.c_str(), header);
    Imf::FrameBuffer fb;
    char* base = reinterpret_cast<char*>(const_cast<float*>(rgb));
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                Imf::Slice(Imf::FLOAT, base + c * sizeof(float), 3 * sizeof(float), 3 * sizeof(float) * size_t(w)));
    out.setFrameBuffer(fb);
    out.writePixels(h);
  } catch (const std::exception& e) {
    throw Error(name + ": cannot write (" + e.what() + ")");
  }
}

}  // namespace shadelab::codec
