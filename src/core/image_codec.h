// The decoders and encoders behind readImage and the writers (core/image.cpp). EXR goes through
// OpenEXR, PNG through libpng and Radiance HDR through stb_image: each maps in a few milliseconds.
// Every other format goes to OpenImageIO, which lives in a plug-in (shadelab-oiio.so) opened only
// when such a file is met: linked in, its ~270 libraries cost every command ~0.8 s at start-up.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace shadelab::codec {

// What a file's header says, known before any pixel is read or allocated.
struct Header {
  int width = 0, height = 0;
  int channels = 0;  // in the file; the decoder delivers RGB whatever this is
  int depth = 1;     // > 1: a volume image (refused)
  // Samples stored as floats (EXR, Radiance HDR, the packed half/float maps): linear values as
  // stored. False: integer samples (PNG; OpenImageIO's formats, whose type is not asked).
  bool floatSamples = false;
  bool alpha = false;  // an A channel readAlpha() delivers (EXR)
};

class Decoder {
 public:
  virtual ~Decoder() = default;
  const Header& header() const { return header_; }
  // Decodes every pixel as linear float RGB, row 0 at the top, into rgb[width * height * 3]
  // (grey replicated, alpha dropped). Throws Error naming the file on corrupt or truncated data.
  virtual void readRgb(float* rgb) = 0;
  // The A channel into a[width * height] when header().alpha; throws Error otherwise.
  virtual void readAlpha(float* a);
 protected:
  Header header_;
};

// Opens path and reads its header; the format is chosen by the file's first bytes, not its name.
// Throws Error naming the file when it cannot be read as an image.
std::unique_ptr<Decoder> openDecoder(const std::string& path);

std::unique_ptr<Decoder> openExr(const std::string& path);
std::unique_ptr<Decoder> openPng(const std::string& path);
std::unique_ptr<Decoder> openHdr(const std::string& path);
std::unique_ptr<Decoder> openOiio(const std::string& path);  // the plug-in
// The lab's packed half/float RGB (core/image_packed.cpp), what the browser build loads.
std::unique_ptr<Decoder> openPacked(const std::string& path);

// Encoders write the whole file at `file`; `name` is the path the user asked for (named in
// errors, and its extension picks OpenImageIO's writer). They throw Error on failure.
void writeExrRgb(const std::string& file, const std::string& name, int w, int h, const float* rgb);
// 8-bit sRGB PNG, written a row at a time (row(y, out) fills w * 3 bytes): no whole-image copy.
void writePngRgb8(const std::string& file, const std::string& name, int w, int h,
                  const std::function<void(int y, uint8_t* row)>& row);
// Packed RGB (.slh half floats, .slf 32-bit floats); throws when a texel exceeds the half range.
void writePackedRgb(const std::string& file, const std::string& name, int w, int h, const float* rgb, bool half);
// Any format OpenImageIO writes, through the plug-in: float data (exr-like) or 8-bit.
void writeOiio(const std::string& file, const std::string& name, int w, int h, bool isFloat, const void* rgb);

}  // namespace shadelab::codec
