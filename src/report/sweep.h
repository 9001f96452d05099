// The speed/accuracy sweep: every technique x its parameters' sweep values x environment,
// measured the same way (src/report/sweep.cpp). It reads the registry, so a technique added
// later appears without code here.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/image.h"
#include "technique/registry.h"

namespace shadelab::report {

struct SweepCase {
  const Technique* technique;
  ParamValues params;
  std::string param, value;  // the swept parameter and its value ("" for the defaults)
};
// The defaults, then one case per sweep value of each parameter that has a sweep.
std::vector<SweepCase> sweepCases(const Technique& t, const ParamValues& base);

struct Measurement {
  std::string technique, family, env, param, value;
  double precomputeMs = 0, frameMsOsmesa = -1, frameMsEgl = -1, cpuMs = 0;
  size_t bytes = 0;
  // Against the exact reference on the same pixels: relative RMSE, max |a - b| over the
  // reference's RMS radiance, 99th percentile of the per-pixel relative error.
  double relRmse = 0, maxRel = 0, p99Rel = 0;
  bool exact = false;                          // the technique is its own reference
};

struct SweepOptions {
  std::vector<std::string> envs;        // files
  std::vector<std::string> techniques;  // empty: all
  std::vector<std::string> backends{"osmesa", "egl"};
  int width = 192, height = 108;  // small: brute-force references are slow
  int frames = 5;                 // timed GL frames per case (after one warm-up)
  bool images = true;             // keep the default case's images for the report
};

struct CaseImages {
  Image render, reference;
};

// Runs the sweep for the config's scene; progress(done, total) after each case.
std::vector<Measurement> runSweep(const LabConfig& c, const SweepOptions& o,
                                  const std::function<void(size_t, size_t, const std::string&)>& progress,
                                  const std::function<void(const Measurement&, const CaseImages&)>& onDefaultCase);

// Pareto front of (time, error): no other row is both faster and more accurate. Indices.
std::vector<size_t> paretoFront(const std::vector<Measurement>& rows, bool byMemory);
double frameMs(const Measurement& m);  // osmesa, else egl, else the CPU twin
double totalMs(const Measurement& m);  // precompute + one frame: what ranking and charts use

}  // namespace shadelab::report
