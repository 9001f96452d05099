// The browser build's codecs: its maps are packed (core/image_packed.cpp, converted at build time
// by shadelab-web-tool), so the page carries no OpenEXR, libpng or OpenImageIO.
#include "core/error.h"
#include "core/image_codec.h"

namespace shadelab::codec {
namespace {
[[noreturn]] void absent(const std::string& path, const char* what) {
  throw Error(path + ": " + what + " is not read or written in the browser build (its maps are packed .slh files)");
}
}  // namespace

std::unique_ptr<Decoder> openExr(const std::string& path) { absent(path, "OpenEXR"); }
std::unique_ptr<Decoder> openPng(const std::string& path) { absent(path, "PNG"); }
std::unique_ptr<Decoder> openHdr(const std::string& path) { absent(path, "Radiance HDR"); }
std::unique_ptr<Decoder> openOiio(const std::string& path) { absent(path, "this format"); }
void writeExrRgb(const std::string&, const std::string& name, int, int, const float*) { absent(name, "OpenEXR"); }
void writePngRgb8(const std::string&, const std::string& name, int, int, const std::function<void(int, uint8_t*)>&) { absent(name, "PNG"); }
void writeOiio(const std::string&, const std::string& name, int, int, bool, const void*) { absent(name, "this format"); }

}  // namespace shadelab::codec
