// The progress line of long runs (core/progress.h): its summary names where the time went, the
// estimate of what is left, and nothing per case off a terminal.
#include <doctest/doctest.h>

#include <cstdio>
#include <string>

#include "core/progress.h"

using namespace shadelab;

TEST_CASE("progress line: the summary counts the cases and names each part - largest first") {
  ProgressLine p("bench test", 3, false);
  p.spend("frames", 1.0);
  p.spend("references", 3.0);
  p.spend("frames", 0.5);
  p.step("a");
  p.step("b");
  const std::string s = p.summary();
  CHECK(s.rfind("bench test: 2 cases in ", 0) == 0);
  const size_t refs = s.find("references 3.0s"), frames = s.find("frames 1.5s");
  REQUIRE(refs != std::string::npos);
  REQUIRE(frames != std::string::npos);
  CHECK(refs < frames);
}

TEST_CASE("progress line: durations read as a person writes them") {
  CHECK(ProgressLine::duration(2.44) == "2.4s");
  CHECK(ProgressLine::duration(42.0) == "42s");
  CHECK(ProgressLine::duration(65.0) == "1m05s");
  CHECK(ProgressLine::duration(3720.0) == "1h02m");
  CHECK(ProgressLine::duration(-1.0) == "0.0s");
}
