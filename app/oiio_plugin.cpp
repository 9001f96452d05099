// shadelab-oiio.so: OpenImageIO behind a C interface (core/oiio_plugin_abi.h), so that "any format
// OpenImageIO reads" stays open to the lab while only the commands that meet such a file load it.
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "core/oiio_plugin_abi.h"

namespace {
void say(char* err, size_t n, const std::string& s) { std::snprintf(err, n, "%s", s.c_str()); }
}  // namespace

extern "C" {

__attribute__((visibility("default"))) int shadelab_oiio_abi(void) { return SHADELAB_OIIO_ABI; }

__attribute__((visibility("default"))) void* shadelab_oiio_open(const char* path, int header[4], char* err, size_t n) {
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      say(err, n, OIIO::geterror());
      return nullptr;
    }
    const OIIO::ImageSpec& s = in->spec();
    header[0] = s.width, header[1] = s.height, header[2] = s.nchannels, header[3] = s.depth;
    return in.release();
  } catch (const std::exception& e) {
    say(err, n, e.what());
    return nullptr;
  }
}

__attribute__((visibility("default"))) int shadelab_oiio_read_rgb(void* handle, float* rgb, char* err, size_t n) {
  try {
    auto* in = static_cast<OIIO::ImageInput*>(handle);
    const OIIO::ImageSpec& s = in->spec();
    const int nc = s.nchannels;
    std::vector<float> buf(size_t(s.width) * s.height * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, buf.data())) {
      say(err, n, in->geterror());
      return 0;
    }
    const size_t count = size_t(s.width) * s.height;
    for (size_t i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = buf[i * nc + (nc >= 3 ? c : 0)];
    return 1;
  } catch (const std::exception& e) {
    say(err, n, e.what());
    return 0;
  }
}

__attribute__((visibility("default"))) void shadelab_oiio_close(void* handle) {
  auto* in = static_cast<OIIO::ImageInput*>(handle);
  in->close();
  std::unique_ptr<OIIO::ImageInput> owned(in);  // OpenImageIO's own deleter
}

__attribute__((visibility("default"))) int shadelab_oiio_write(const char* file, const char* name, int w, int h, int isFloat,
                                                               const void* rgb, char* err, size_t n) {
  try {
    auto out = OIIO::ImageOutput::create(name);
    if (!out) {
      say(err, n, "no writer for this file type (" + OIIO::geterror() + ")");
      return 0;
    }
    OIIO::ImageSpec spec(w, h, 3, isFloat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    if (isFloat) spec.attribute("compression", "zip");
    if (!(out->open(file, spec) && out->write_image(spec.format, rgb) && out->close())) {
      say(err, n, out->geterror());
      return 0;
    }
    return 1;
  } catch (const std::exception& e) {
    say(err, n, e.what());
    return 0;
  }
}

}  // extern "C"
