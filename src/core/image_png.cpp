// PNG through libpng (the reference implementation, which checks every chunk's CRC and says what
// is wrong), and Radiance HDR through stb_image (Debian's libstb), which libpng and OpenEXR do
// not read.
//
// A PNG's samples become linear values by its colour chunks (docs/usage.md, "Images read"):
//  - sRGB, or an iCCP profile that is sRGB (one libpng knows, or named "sRGB..."): the sRGB
//    transfer function is undone (IEC 61966-2-1);
//  - else gAMA g: linear = stored^(1/g), the PNG specification's meaning (g = 1/2.2: a 2.2
//    power; g = 1: read as stored), for g in [0.1, 10];
//  - no colour chunk at all: sRGB, as every browser and viewer shows such a file;
//  - cHRM with primaries or white other than sRGB's (within 0.01), an iCCP profile that is not
//    sRGB, or a gAMA outside [0.1, 10]: refused, naming the chunk (the lab works in linear sRGB
//    primaries and converts no gamut).
#include <png.h>
#include <stb/stb_image.h>

#include <csetjmp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_codec.h"

namespace shadelab::codec {
namespace {

// libpng reports errors by longjmp: this holds the jump and the message (plain data only, so no
// destructor is skipped by the jump).
struct PngJump {
  jmp_buf jump;
  char message[256] = "";
};

extern "C" void pngError(png_structp png, png_const_charp msg) {
  auto* j = static_cast<PngJump*>(png_get_error_ptr(png));
  std::snprintf(j->message, sizeof j->message, "%s", msg ? msg : "libpng error");
  longjmp(j->jump, 1);
}
extern "C" void pngWarning(png_structp, png_const_charp) {}  // benign: the rules below decide

enum class Transfer { Srgb, Power, Linear };

float srgbDecode(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

bool near(double a, double b) { return std::fabs(a - b) <= 0.01; }

class PngDecoder final : public Decoder {
 public:
  explicit PngDecoder(const std::string& path) : path_(path) {
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, &jump_, pngError, pngWarning);
    if (png_) info_ = png_create_info_struct(png_);
    if (!png_ || !info_) {
      close();
      throw Error(path + ": cannot read as a PNG image (out of memory)");
    }
    if (!readHeader()) {
      const std::string why = jump_.message;
      close();
      throw Error(path + ": cannot read as a PNG image (" + why + ")");
    }
    const std::string refused = colourRule();
    if (!refused.empty()) {
      close();
      throw Error(path + ": " + refused);
    }
  }
  ~PngDecoder() override { close(); }

  void readRgb(float* rgb) override {
    // A table from each stored value to its linear value.
    const int levels = sixteen_ ? 65536 : 256;
    std::vector<float> lut(static_cast<size_t>(levels));
    for (int v = 0; v < levels; ++v) {
      const float c = float(v) / float(levels - 1);
      lut[size_t(v)] = transfer_ == Transfer::Srgb ? srgbDecode(c)
                       : transfer_ == Transfer::Power ? float(std::pow(double(c), 1.0 / gamma_))
                                                      : c;
    }
    const size_t w = size_t(header_.width), h = size_t(header_.height), bytesPerSample = sixteen_ ? 2 : 1;
    const size_t rowBytes = w * 3 * bytesPerSample;
    // Interlaced files are decoded whole (their passes fill every row); others row by row.
    std::vector<png_byte> data(interlaced_ ? rowBytes * h : rowBytes);
    std::vector<png_bytep> rows(interlaced_ ? h : 1);
    for (size_t y = 0; y < rows.size(); ++y) rows[y] = data.data() + y * rowBytes;
    if (!readRows(rows, rgb, lut)) throw Error(path_ + ": corrupt or truncated image data (" + jump_.message + ")");
  }

 private:
  // Within setjmp: no object with a destructor lives in these two frames across libpng calls.
  bool readHeader() {
    if (setjmp(jump_.jump)) return false;
    png_set_user_limits(png_, 1u << 20, 1u << 20);  // the lab's own limit is checked from the header
    png_init_io(png_, file_);
    png_read_info(png_, info_);
    png_uint_32 w = 0, h = 0;
    int depth = 0, colour = 0, interlace = 0;
    png_get_IHDR(png_, info_, &w, &h, &depth, &colour, &interlace, nullptr, nullptr);
    header_.width = int(std::min<png_uint_32>(w, 1u << 30));
    header_.height = int(std::min<png_uint_32>(h, 1u << 30));
    header_.channels = png_get_channels(png_, info_);
    sixteen_ = depth == 16;
    interlaced_ = interlace != PNG_INTERLACE_NONE;
    colour_ = colour;
    return true;
  }

  bool readRows(std::vector<png_bytep>& rows, float* rgb, const std::vector<float>& lut) {
    if (setjmp(jump_.jump)) return false;
    png_set_expand(png_);  // palette -> RGB, grey below 8 bits -> 8, tRNS -> alpha
    png_set_strip_alpha(png_);
    if (!(colour_ & PNG_COLOR_MASK_COLOR)) png_set_gray_to_rgb(png_);
    if (interlaced_) png_set_interlace_handling(png_);
    png_read_update_info(png_, info_);
    const size_t w = size_t(header_.width), h = size_t(header_.height);
    auto convert = [&](const png_byte* row, size_t y) {
      float* out = rgb + y * w * 3;
      if (sixteen_)
        for (size_t i = 0; i < w * 3; ++i) out[i] = lut[size_t(row[2 * i]) << 8 | row[2 * i + 1]];
      else
        for (size_t i = 0; i < w * 3; ++i) out[i] = lut[row[i]];
    };
    if (interlaced_) {
      png_read_image(png_, rows.data());
      for (size_t y = 0; y < h; ++y) convert(rows[y], y);
    } else {
      for (size_t y = 0; y < h; ++y) {
        png_read_row(png_, rows[0], nullptr);
        convert(rows[0], y);
      }
    }
    png_read_end(png_, nullptr);
    return true;
  }

  // The transfer function the chunks give, or why the file is refused ("" when read).
  std::string colourRule() {
    int intent = 0;
    const bool srgb = png_get_sRGB(png_, info_, &intent) != 0;
    png_charp name = nullptr;
    int compression = 0;
    png_bytep profile = nullptr;
    png_uint_32 length = 0;
    if (!srgb && png_get_iCCP(png_, info_, &name, &compression, &profile, &length)) {
      std::string n = name ? name : "";
      std::string lower = n;
      for (char& c : lower) c = char(std::tolower((unsigned char)c));
      if (lower.find("srgb") == std::string::npos)
        return "its iCCP chunk holds an ICC profile ('" + n.substr(0, 60) + "') that is not sRGB; the lab reads sRGB, "
               "gAMA-tagged or untagged PNGs only (convert it to sRGB first)";
      transfer_ = Transfer::Srgb;
      return "";
    }
    if (srgb) {
      transfer_ = Transfer::Srgb;
      return "";
    }
    double wx, wy, rx, ry, gx, gy, bx, by;
    if (png_get_cHRM(png_, info_, &wx, &wy, &rx, &ry, &gx, &gy, &bx, &by)) {
      if (!(near(rx, 0.64) && near(ry, 0.33) && near(gx, 0.30) && near(gy, 0.60) && near(bx, 0.15) && near(by, 0.06) &&
            near(wx, 0.3127) && near(wy, 0.3290))) {
        char b[256];
        std::snprintf(b, sizeof b,
                      "its cHRM chunk gives primaries R (%.3f, %.3f) G (%.3f, %.3f) B (%.3f, %.3f), white (%.4f, %.4f), not "
                      "sRGB's; the lab converts no gamut (convert it to sRGB first)",
                      rx, ry, gx, gy, bx, by, wx, wy);
        return b;
      }
    }
    double g = 0;
    if (png_get_gAMA(png_, info_, &g)) {
      if (!(g >= 0.1 && g <= 10.0)) {
        char b[160];
        std::snprintf(b, sizeof b, "its gAMA chunk gives gamma %g, outside [0.1, 10] (1/2.2 = 0.45455: a 2.2 power; 1: linear)", g);
        return b;
      }
      gamma_ = g;
      transfer_ = std::fabs(g - 1.0) < 1e-3 ? Transfer::Linear : Transfer::Power;
      return "";
    }
    transfer_ = Transfer::Srgb;  // untagged
    return "";
  }

  void close() {
    if (png_) png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr);
    png_ = nullptr, info_ = nullptr;
    if (file_) std::fclose(file_);
    file_ = nullptr;
  }

  std::string path_;
  std::FILE* file_ = nullptr;
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
  PngJump jump_;
  Transfer transfer_ = Transfer::Srgb;
  double gamma_ = 1.0;
  bool sixteen_ = false, interlaced_ = false;
  int colour_ = 0;
};

// Radiance RGBE through stb_image. stb reads only the common "-Y H +X W" orientation with LF
// line ends; the header is read here instead (any of the eight orientations of Radiance's
// resolution string, LF or CRLF), stb is given the canonical header and the file's pixel data,
// and the scanlines are put in place (row 0 at the top, x to the right) afterwards.
class HdrDecoder final : public Decoder {
 public:
  explicit HdrDecoder(const std::string& path) : path_(path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
    const std::string why = readHeader(f);
    dataOffset_ = std::ftell(f);
    std::fclose(f);
    if (!why.empty()) throw Error(path + ": cannot read as a Radiance HDR image (" + why + ")");
    const bool yMajor = axis1_ == 'Y';
    header_.width = yMajor ? n2_ : n1_;
    header_.height = yMajor ? n1_ : n2_;
    header_.channels = 3;
    header_.floatSamples = true;  // RGBE: a shared exponent, linear
  }

  // stb_image reads zeros past the end of a file instead of failing, and its RLE loop takes a
  // zero as a run of length 0 and never ends (a cut 8x4 file hung). Past the end the reader
  // serves 0xFF instead (a run of 127: too long, or progress) and notes that the decoder
  // wanted bytes the file lacks, which is then an error.
  struct Reader {
    std::FILE* f = nullptr;
    std::string prefix;  // the canonical header, served before the file's pixel data
    size_t served = 0;
    bool wantedMore = false;
    static int read(void* u, char* data, int size) {
      auto* r = static_cast<Reader*>(u);
      size_t got = 0;
      if (r->served < r->prefix.size()) {
        got = std::min(r->prefix.size() - r->served, size_t(size));
        std::memcpy(data, r->prefix.data() + r->served, got);
        r->served += got;
      }
      if (got < size_t(size)) got += std::fread(data + got, 1, size_t(size) - got, r->f);
      if (got == 0 && size > 0) {  // a read that found nothing (a short one is stb reading ahead)
        std::memset(data, 0xFF, size_t(size));
        r->wantedMore = true;
        got = size_t(size);
      }
      return int(got);
    }
    static void skip(void* u, int n) {
      auto* r = static_cast<Reader*>(u);
      const size_t inPrefix = std::min(r->prefix.size() - r->served, size_t(std::max(n, 0)));
      r->served += inPrefix;
      std::fseek(r->f, long(n) - long(inPrefix), SEEK_CUR);
    }
    static int eof(void* u) {
      auto* r = static_cast<Reader*>(u);
      return r->served >= r->prefix.size() && std::feof(r->f);
    }
  };

  void readRgb(float* rgb) override {
    int w = 0, h = 0, n = 0;
    Reader r;
    r.f = std::fopen(path_.c_str(), "rb");
    if (!r.f) throw Error(path_ + ": cannot open");
    std::fseek(r.f, dataOffset_, SEEK_SET);
    r.prefix = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(n1_) + " +X " + std::to_string(n2_) + "\n";
    const stbi_io_callbacks cb{&Reader::read, &Reader::skip, &Reader::eof};
    float* data = stbi_loadf_from_callbacks(&cb, &r, &w, &h, &n, 3);
    std::fclose(r.f);
    if (!data) throw Error(path_ + ": corrupt or truncated image data (" + stbi_failure_reason() + ")");
    if (r.wantedMore) {
      stbi_image_free(data);
      throw Error(path_ + ": truncated image data (the file ends before its pixels do)");
    }
    if (w != n2_ || h != n1_) {
      stbi_image_free(data);
      throw Error(path_ + ": the file changed while it was read");
    }
    // Scanline i, pixel j of the file -> (x, y) of the image.
    const size_t W = size_t(header_.width);
    for (int i = 0; i < n1_; ++i)
      for (int j = 0; j < n2_; ++j) {
        // Image rows go down and columns right: "-Y" scans from the top, "+X" from the left.
        int x, y;
        if (axis1_ == 'Y') y = sign1_ == '-' ? i : n1_ - 1 - i, x = sign2_ == '+' ? j : n2_ - 1 - j;
        else x = sign1_ == '+' ? i : n1_ - 1 - i, y = sign2_ == '-' ? j : n2_ - 1 - j;
        std::memcpy(rgb + (size_t(y) * W + size_t(x)) * 3, data + (size_t(i) * size_t(n2_) + size_t(j)) * 3, 3 * sizeof(float));
      }
    stbi_image_free(data);
  }

 private:
  // The header up to and including the resolution line; "" when it is valid.
  std::string readHeader(std::FILE* f) {
    auto line = [&](std::string& s) {
      s.clear();
      for (int c; (c = std::fgetc(f)) != EOF;) {
        if (c == '\n') break;
        if (s.size() > 4096) return false;
        s += char(c);
      }
      if (!s.empty() && s.back() == '\r') s.pop_back();
      return !std::feof(f) || !s.empty();
    };
    std::string s;
    if (!line(s) || (s != "#?RADIANCE" && s != "#?RGBE")) return "no #?RADIANCE or #?RGBE signature";
    for (int lines = 0;; ++lines) {
      if (lines > 1000 || !line(s)) return "the header does not end (no blank line before the resolution)";
      if (s.empty()) break;
      if (s.rfind("FORMAT=", 0) == 0 && s != "FORMAT=32-bit_rle_rgbe")
        return "FORMAT '" + s.substr(7, 40) + "': only 32-bit_rle_rgbe is read";
    }
    if (!line(s)) return "no resolution line";
    char a1[3] = "", a2[3] = "";
    long long n1 = 0, n2 = 0;
    char extra = 0;
    if (std::sscanf(s.c_str(), "%2s %lld %2s %lld %c", a1, &n1, a2, &n2, &extra) != 4)
      return "resolution line '" + s.substr(0, 40) + "' is not like '-Y 512 +X 1024'";
    auto valid = [](const char* a) { return (a[0] == '-' || a[0] == '+') && (a[1] == 'X' || a[1] == 'Y') && a[2] == 0; };
    if (!valid(a1) || !valid(a2) || a1[1] == a2[1]) return "resolution line '" + s.substr(0, 40) + "' names no orientation";
    if (n1 <= 0 || n2 <= 0 || n1 > (1 << 30) || n2 > (1 << 30)) return "resolution line '" + s.substr(0, 40) + "' has no pixels";
    sign1_ = a1[0], axis1_ = a1[1], sign2_ = a2[0];
    n1_ = int(n1), n2_ = int(n2);
    return "";
  }

  std::string path_;
  long dataOffset_ = 0;
  char sign1_ = '-', axis1_ = 'Y', sign2_ = '+';
  int n1_ = 0, n2_ = 0;
};

}  // namespace

std::unique_ptr<Decoder> openPng(const std::string& path) { return std::make_unique<PngDecoder>(path); }
std::unique_ptr<Decoder> openHdr(const std::string& path) { return std::make_unique<HdrDecoder>(path); }

namespace {
// Within setjmp: the rows are written through a buffer owned by the caller.
bool writeRows(png_structp png, png_infop info, std::FILE* f, int w, int h, png_bytep row,
               const std::function<void(int, uint8_t*)>& fill) {
  if (setjmp(static_cast<PngJump*>(png_get_error_ptr(png))->jump)) return false;
  png_init_io(png, f);
  // zlib level 4 rather than libpng's default 6: lossless either way (the same pixels), for less
  // than half the CPU a write; files about 6% bigger for render's 640x360 frames, 2% for the
  // bench's 192x108 case images.
  png_set_compression_level(png, 4);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);  // sRGB, with gAMA and cHRM for old readers
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    fill(y, row);
    png_write_row(png, row);
  }
  png_write_end(png, info);
  return true;
}
}  // namespace

void writePngRgb8(const std::string& file, const std::string& name, int w, int h,
                  const std::function<void(int y, uint8_t* row)>& fill) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) throw Error(name + ": cannot write (" + std::strerror(errno) + ")");
  PngJump jump;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &jump, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<png_byte> row(size_t(w) * 3);
  bool ok = png && info && writeRows(png, info, f, w, h, row.data(), fill);
  if (png) png_destroy_write_struct(&png, info ? &info : nullptr);
  errno = 0;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw Error(name + ": cannot write (" + (*jump.message ? std::string(jump.message) : std::strerror(errno ? errno : EIO)) + ")");
}

}  // namespace shadelab::codec
