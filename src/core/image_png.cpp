// PNG through libpng's simplified API (the reference implementation, which checks every chunk's
// CRC and says what is wrong), and Radiance HDR through stb_image (Debian's libstb), which libpng
// and OpenEXR do not read.
#include <png.h>
#include <stb/stb_image.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/image_codec.h"

namespace shadelab::codec {
namespace {

class PngDecoder final : public Decoder {
 public:
  explicit PngDecoder(const std::string& path) : path_(path) {
    std::memset(&img_, 0, sizeof img_);
    img_.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img_, path.c_str()))
      throw Error(path + ": cannot read as a PNG image (" + img_.message + ")");
    header_.width = int(img_.width);
    header_.height = int(img_.height);
    header_.channels = int(PNG_IMAGE_SAMPLE_CHANNELS(img_.format));
  }
  ~PngDecoder() override { png_image_free(&img_); }

  // Values as stored, scaled to [0, 1] (no transfer function is undone, as OpenImageIO reads them):
  // 8-bit files as 8-bit, 16-bit files as 16-bit.
  void readRgb(float* rgb) override {
    const bool sixteen = (img_.format & PNG_FORMAT_FLAG_LINEAR) != 0;
    img_.format = sixteen ? PNG_FORMAT_LINEAR_RGB : PNG_FORMAT_RGB;
    const size_t n = size_t(img_.width) * img_.height * 3;
    std::vector<png_uint_16> buf16(sixteen ? n : 0);
    std::vector<png_byte> buf8(sixteen ? 0 : n);
    void* dst = sixteen ? static_cast<void*>(buf16.data()) : static_cast<void*>(buf8.data());
    if (!png_image_finish_read(&img_, nullptr, dst, 0, nullptr))
      throw Error(path_ + ": corrupt or truncated image data (" + img_.message + ")");
    for (size_t i = 0; i < n; ++i) rgb[i] = sixteen ? buf16[i] / 65535.0f : buf8[i] / 255.0f;
  }

 private:
  std::string path_;
  png_image img_;
};

class HdrDecoder final : public Decoder {
 public:
  explicit HdrDecoder(const std::string& path) : path_(path) {
    int w = 0, h = 0, n = 0;
    if (!stbi_info(path.c_str(), &w, &h, &n))
      throw Error(path + ": cannot read as a Radiance HDR image (" + stbi_failure_reason() + ")");
    header_.width = w;
    header_.height = h;
    header_.channels = n;
  }

  // stb_image reads zeros past the end of a flat (non-RLE) file instead of failing: the reader
  // below notes a read that found nothing, i.e. the decoder wanted bytes the file lacks.
  struct Reader {
    std::FILE* f = nullptr;
    bool wantedMore = false;
    static int read(void* u, char* data, int size) {
      auto* r = static_cast<Reader*>(u);
      const size_t got = std::fread(data, 1, size_t(size), r->f);
      if (got == 0) r->wantedMore = true;
      return int(got);
    }
    static void skip(void* u, int n) { std::fseek(static_cast<Reader*>(u)->f, n, SEEK_CUR); }
    static int eof(void* u) { return std::feof(static_cast<Reader*>(u)->f); }
  };

  void readRgb(float* rgb) override {
    int w = 0, h = 0, n = 0;
    Reader r;
    r.f = std::fopen(path_.c_str(), "rb");
    if (!r.f) throw Error(path_ + ": cannot open");
    const stbi_io_callbacks cb{&Reader::read, &Reader::skip, &Reader::eof};
    float* data = stbi_loadf_from_callbacks(&cb, &r, &w, &h, &n, 3);
    std::fclose(r.f);
    if (!data) throw Error(path_ + ": corrupt or truncated image data (" + stbi_failure_reason() + ")");
    if (r.wantedMore) {
      stbi_image_free(data);
      throw Error(path_ + ": truncated image data (the file ends before its pixels do)");
    }
    if (w != header_.width || h != header_.height) {
      stbi_image_free(data);
      throw Error(path_ + ": the file changed while it was read");
    }
    std::memcpy(rgb, data, size_t(w) * h * 3 * sizeof(float));
    stbi_image_free(data);
  }

 private:
  std::string path_;
};

}  // namespace

std::unique_ptr<Decoder> openPng(const std::string& path) { return std::make_unique<PngDecoder>(path); }
std::unique_ptr<Decoder> openHdr(const std::string& path) { return std::make_unique<HdrDecoder>(path); }

void writePngRgb8(const std::string& file, const std::string& name, int w, int h, const uint8_t* rgb) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  img.width = png_uint_32(w);
  img.height = png_uint_32(h);
  img.format = PNG_FORMAT_RGB;  // 8-bit sRGB: libpng writes the sRGB chunk
  if (!png_image_write_to_file(&img, file.c_str(), 0, rgb, 0, nullptr)) {
    const std::string why = img.message;
    png_image_free(&img);
    throw Error(name + ": cannot write (" + why + ")");
  }
}

}  // namespace shadelab::codec
