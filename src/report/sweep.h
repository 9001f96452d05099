// The speed/accuracy sweep: every technique x its parameters' sweep values x environment,
// measured the same way (src/report/sweep.cpp). It reads the registry, so a technique added
// later appears without code here.
#pragma once

#include "core/progress.h"
#include <functional>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/diff.h"
#include "core/image.h"
#include "technique/registry.h"

namespace shadelab::report {

struct SweepCase {
  const Technique* technique;
  ParamValues params;
  // The swept parameter and its value ("" for the defaults); a value that needs other settings
  // (ParamSpec::sweepWith) names them: "8 (method=1)". A grid's: "order,window" and "4,hann".
  std::string param, value;
  bool changesReference = false;  // ParamSpec::sweepChangesReference
  std::string label() const;      // "defaults", "order=4", "order=4 window=hann"
};
// The defaults, then one case per sweep value of each parameter that has a sweep.
std::vector<SweepCase> sweepCases(const Technique& t, const ParamValues& base);
// Every combination of the base value and the sweep values of parameters a and b (the rest at
// base): e.g. SH order x window, the ringing table. Throws Error for a parameter t does not have.
std::vector<SweepCase> sweepGrid(const Technique& t, const ParamValues& base, const std::string& a, const std::string& b);

struct Measurement {
  std::string technique, family, env, param, value;
  double precomputeMs = 0, frameMsOsmesa = -1, frameMsEgl = -1, cpuMs = 0;
  size_t bytes = 0;
  // Against the technique's reference (at kReferenceQuality, render/job.h) over the object's
  // pixels, the figures of core/diff.h; display space after the config's exposure and tone map.
  size_t pixels = 0;
  double relRmse = 0, maxRel = 0, p99Rel = 0, maxAbsOverPeak = 0, displayRmse = 0, displayMax = 0;
  double frameRelRmse = 0;  // relative RMSE over the whole frame, background included
  // The first GL backend's frame against the CPU twin by the one acceptance rule (core/diff.h) with
  // the case's tolerance: PASS, WARN or FAIL; "" when no GL backend ran.
  std::string twinVerdict;
  // The reference's own error: the reference against itself at kCheckQuality on the refPixels
  // object pixels of the kCheckStride lattice, the same figures (0 for an exact technique, whose
  // reference is its own twin).
  int referenceQuality = 1;
  size_t refPixels = 0;
  double refRelRmse = 0, refP99Rel = 0, refDisplayRmse = 0;
  double referenceMs = 0;        // rendering both references (0 when read from the cache)
  bool referenceCached = false;
  // A figure under kWellAbove times the reference's own error says little about the technique.
  bool relNearReference = false, displayNearReference = false;
  bool exact = false;  // the technique is its own reference
};
inline constexpr double kWellAbove = 3.0;

struct SweepOptions {
  std::vector<std::string> envs;        // files
  std::vector<std::string> techniques;  // empty: all
  std::vector<std::string> backends{"osmesa", "egl"};
  int width = 192, height = 108;  // small: brute-force references are slow
  int frames = 5;                 // timed GL frames per case (after one warm-up)
  bool images = true;             // keep each case's images for the report
  std::string cacheDir;           // converged references kept here between runs ("" : none)
  std::string precomputeCacheDir;  // precomputes kept here (report/precompute_store.h; "" : none)
  ProgressLine* progressLine = nullptr;  // where the time went (references, frames, ...), when given
  // When given: the techniques not measured, each with why (it shades only kinds of light the
  // config's [[lights]] do not hold: its frame would be black against a black reference).
  std::vector<std::pair<std::string, std::string>>* unmeasured = nullptr;
};

struct CaseImages {
  Image render, reference;
  PixelMask mask;
  bool ownReference = false;  // the case's own reference (a swept material), not its defaults'
};

// Runs the sweep for the config's scene; progress(done, total) after each case, onCase (when
// given) with each case's images, the defaults case first for each technique and environment.
std::vector<Measurement> runSweep(const LabConfig& c, const SweepOptions& o,
                                  const std::function<void(size_t, size_t, const std::string&)>& progress,
                                  const std::function<void(const Measurement&, const CaseImages&)>& onCase);

// The measure a chart or the advisor ranks by: "rel_rmse" or "display_rmse".
double errorOf(const Measurement& m, const std::string& metric);  // throws Error for another name

// Pareto front of (time, error): no other row is both faster and more accurate. Indices.
std::vector<size_t> paretoFront(const std::vector<Measurement>& rows, bool byMemory, const std::string& metric = "rel_rmse");
double frameMs(const Measurement& m);  // osmesa, else egl, else the CPU twin
double totalMs(const Measurement& m);  // precompute + one frame: what ranking and charts use

}  // namespace shadelab::report
