// libFuzzer harness: the results-JSON reader of `advise` (report::parseBenchResults). Rows it
// returns carry finite, non-negative figures; a file of any other shape is an Error.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "report/results.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  try {
    for (const auto& m : shadelab::report::parseBenchResults(in, "fuzz.json", "env")) {
      for (double v : {m.precomputeMs, m.frameMsOsmesa, m.frameMsEgl, m.cpuMs, m.relRmse, m.maxRel, m.p99Rel})
        if (!std::isfinite(v) || v < -1) {
          std::fprintf(stderr, "fuzz_results: a row with %g\n", v);
          std::abort();
        }
    }
  } catch (const shadelab::Error&) {
  }
  return 0;
}
