// The sweep's cases on the progress line (core/progress.h), as `bench` and `advise` show them: an
// updating line on a terminal, a line per case otherwise, and where the time went at the end;
// none of it on a stdout that carries the JSON (--json).
#pragma once
#include <string>

#include "core/progress.h"

namespace shadelab::cli {

struct SweepProgress {
  ProgressLine line;
  explicit SweepProgress(bool stdoutCarriesData) : line("bench", 0, ProgressStreams::standard(stdoutCarriesData)) {}
  void operator()(size_t done, size_t total, const std::string& what) {
    line.setTotal(total);
    line.step(what);
    if (done == total) line.finish();
  }
};

}  // namespace shadelab::cli
