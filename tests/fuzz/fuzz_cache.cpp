// libFuzzer harness: a reference-cache entry (report/reference_entry.h) as bench reads it. The
// input is the file; the entry is looked up for an 8x4 frame under the key it would carry. What
// is read must be an 8x4 pair of finite images; anything else must be a miss (the entry
// discarded), never a crash, a large allocation or a hang.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "report/reference_entry.h"

using namespace shadelab;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = "/tmp/shadelab-fuzz-cache-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string key = "equirect-mirror-0123456789abcdef";
  std::ofstream(dir + "/" + key + ".ref", std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  const auto r = report::readCachedReference(dir, key, 8, 4);
  if (r) {
    for (const Image* img : {&r->reference, &r->check}) {
      if (img->width != 8 || img->height != 4) {
        std::fprintf(stdout, "fuzz_cache: an entry of another size was taken\n");
        std::abort();
      }
      for (const glm::vec3& p : img->pixels)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          std::fprintf(stdout, "fuzz_cache: a non-finite value was taken\n");
          std::abort();
        }
    }
  }
  std::error_code ec;
  std::filesystem::remove(dir + "/" + key + ".ref", ec);
  return 0;
}
