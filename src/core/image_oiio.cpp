// Every format besides EXR, PNG and HDR: OpenImageIO, in a plug-in opened on first use.
#include <vector>

#include "core/error.h"
#include "core/image_codec.h"
#include "core/oiio_plugin_abi.h"
#include "core/plugin.h"

namespace shadelab::codec {
namespace {

constexpr const char* kPlugin = "shadelab-oiio.so";

struct OiioApi {
  shadelab_oiio_open_fn open;
  shadelab_oiio_read_rgb_fn read;
  shadelab_oiio_close_fn close;
  shadelab_oiio_write_fn write;
};

const OiioApi& api() {
  static const OiioApi a = [] {
    void* h = openPlugin(kPlugin);
    auto abi = reinterpret_cast<shadelab_oiio_abi_fn>(pluginSymbol(h, kPlugin, "shadelab_oiio_abi"));
    if (abi() != SHADELAB_OIIO_ABI) throw Error(std::string("the plug-in ") + kPlugin + " is from another version of shadelab");
    return OiioApi{reinterpret_cast<shadelab_oiio_open_fn>(pluginSymbol(h, kPlugin, "shadelab_oiio_open")),
                   reinterpret_cast<shadelab_oiio_read_rgb_fn>(pluginSymbol(h, kPlugin, "shadelab_oiio_read_rgb")),
                   reinterpret_cast<shadelab_oiio_close_fn>(pluginSymbol(h, kPlugin, "shadelab_oiio_close")),
                   reinterpret_cast<shadelab_oiio_write_fn>(pluginSymbol(h, kPlugin, "shadelab_oiio_write"))};
  }();
  return a;
}

class OiioDecoder final : public Decoder {
 public:
  explicit OiioDecoder(const std::string& path) : path_(path) {
    const OiioApi& a = api();
    char err[1024] = "";
    int hdr[4] = {};
    in_ = a.open(path.c_str(), hdr, err, sizeof err);
    if (!in_) throw Error(path + ": cannot read as an image (" + (*err ? err : "unknown or unsupported format") + ")");
    header_ = Header{hdr[0], hdr[1], hdr[2], hdr[3]};
  }
  ~OiioDecoder() override {
    if (in_) api().close(in_);
  }
  void readRgb(float* rgb) override {
    char err[1024] = "";
    if (!api().read(in_, rgb, err, sizeof err))
      throw Error(path_ + ": corrupt or truncated image data (" + (*err ? err : "read failed") + ")");
  }
 private:
  std::string path_;
  void* in_ = nullptr;
};

}  // namespace

std::unique_ptr<Decoder> openOiio(const std::string& path) { return std::make_unique<OiioDecoder>(path); }

void writeOiio(const std::string& file, const std::string& name, int w, int h, bool isFloat, const void* rgb) {
  char err[1024] = "";
  if (!api().write(file.c_str(), name.c_str(), w, h, isFloat ? 1 : 0, rgb, err, sizeof err))
    throw Error(name + ": cannot write (" + err + ")");
}

}  // namespace shadelab::codec
