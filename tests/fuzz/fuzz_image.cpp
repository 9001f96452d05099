// libFuzzer harness: image loading and sanitising (readImage, then makeEnvironment). The first
// byte picks the file type (exr, hdr, png, pfm); the rest is the file. Every texel that comes
// out must be finite, >= 0 and <= limits::kMaxTexel; any failure must be an Error.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "core/image.h"
#include "core/limits.h"
#include "scene/environment.h"

using namespace shadelab;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* exts[] = {".exr", ".hdr", ".png", ".pfm"};
  const std::string path = "/tmp/shadelab-fuzz-image-" + std::to_string(getpid()) + exts[data[0] % 4];
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  try {
    Image img = readImage(path);
    for (const glm::vec3& p : img.pixels)
      for (int c = 0; c < 3; ++c)
        if (!(p[c] >= 0.0f && p[c] <= limits::kMaxTexel)) {
          std::fprintf(stdout, "fuzz_image: texel %g after sanitising\n", double(p[c]));
          std::abort();
        }
    if (img.width == 2 * img.height) {
      const Environment env = makeEnvironment(std::move(img), 30.0f, 30.0f, path);
      for (const Image& l : env.map.levels)
        for (const glm::vec3& p : l.pixels)
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
            std::fprintf(stdout, "fuzz_image: non-finite texel in the environment's mip chain\n");
            std::abort();
          }
    }
  } catch (const Error&) {
  }
  return 0;
}
