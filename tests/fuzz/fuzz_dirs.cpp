// libFuzzer harness: the `eval --dirs` parser (limits::parseDirs). Every direction it returns
// must be finite and of unit length; anything else must be an Error.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "core/limits.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  try {
    for (const glm::vec3& d : shadelab::limits::parseDirs(in, "fuzz.txt")) {
      const double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
      if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || std::fabs(len - 1) > 1e-5) {
        std::fprintf(stderr, "fuzz_dirs: bad direction %g %g %g\n", d.x, d.y, d.z);
        std::abort();
      }
    }
  } catch (const shadelab::Error&) {
  }
  return 0;
}
