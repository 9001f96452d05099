// The lab's one error module: the figures `compare`, `bench`, `advise`, the app, `maps`,
// `prefilter --check` and every benchmark print, and the false-colour error map. The formulas
// (docs/measuring.md, "Error figures") are written here once.
//
// Figures are statistics over a set of samples: the pixels of a mask (the pixels where the
// object is: render/job.h surfaceMask()), every pixel of a frame, or a list of values (texels,
// directions). a is measured, b is the reference; |.| is the RGB Euclidean norm.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/image.h"

namespace shadelab {

// Which pixels a figure is over: one byte per pixel (row 0 the top), non-zero = measured.
struct PixelMask {
  int width = 0, height = 0;
  std::vector<uint8_t> on;
  size_t count() const;
};

// The display a figure the eye judges is seen through: the config's exposure and tone map, then
// sRGB (displayTransform(), as the PNGs are written).
struct DisplaySpec {
  float exposureEV = 0.0f;
  ToneMap tonemap = ToneMap::Aces;
};

struct DiffOptions {
  const PixelMask* mask = nullptr;     // null: the whole frame
  std::optional<DisplaySpec> display{};  // null: no display-space figures
};

struct DiffStats {
  size_t pixels = 0;        // samples measured (the mask's pixels, or all)
  bool masked = false;
  double rmse = 0;          // sqrt(mean |a - b|^2)
  double refRms = 0;        // sqrt(mean |b|^2)
  double relRmse = 0;       // rmse / refRms
  double maxAbs = 0;        // largest |a - b| and where it is (pixel, or sample index in maxX)
  int maxX = -1, maxY = -1;
  double peak = 0;          // largest |b|
  double maxAbsOverPeak = 0;  // maxAbs / peak
  // Per-sample relative error r = |a - b| / max(|b|, kRelFloor * refRms): max and 99th percentile.
  double maxRel = 0, p99Rel = 0;
  double outlierFraction = 0;  // share of samples with r > kOutlierRelError
  size_t nonFinite = 0;     // samples of a that are NaN or Inf (their r is infinite)
  // Display space, in 8-bit sRGB code values (255 x the display value, not rounded), per
  // channel: RMS and largest difference. -1 when no DisplaySpec was given.
  double displayRmse = -1, displayMax = -1;
};

// The floor of the per-sample relative error, as a share of the reference's RMS: it keeps
// black samples from turning float noise into huge ratios, and is low enough that a systematic
// 1e-3 relative error where the reference is 1e-3 of its RMS still reads about 1e-3 (a floor at
// 1% of the RMS hid it; tests/test_diff.cpp).
inline constexpr double kRelFloor = 1e-4;
inline constexpr double kOutlierRelError = 0.02;

// Throws Error when the sizes (or the mask's) differ.
DiffStats diffImages(const Image& a, const Image& b, const DiffOptions& o = {});
// The same figures over lists of values (no display space: there is no image).
DiffStats diffValues(std::span<const glm::dvec3> a, std::span<const glm::dvec3> b);
DiffStats diffValues(std::span<const glm::vec3> a, std::span<const glm::dvec3> b);

// The lab's one acceptance rule: a measured set of samples against the set it should equal (a GPU
// frame against its CPU twin, a render against a file). compare, the branch tests, the app and the
// benchmarks all judge by it. Pass, warn (relRmse over warnRelRmse) or fail (a non-finite sample,
// or relRmse, the outlier share or p99Rel over its level), with each level crossed named.
struct Verdict {
  enum Code { Pass = 0, Warn = 1, Fail = 2 };
  Code code = Pass;
  std::vector<std::string> reasons;  // e.g. "p99 rel 1.0e-03 > 2.0e-04"; empty on a pass
  bool accepted() const { return code != Fail; }
  const char* name() const;  // PASS, WARN, FAIL
  std::string why() const;   // the reasons joined by "; " ("within every level" on a pass)
};

struct FailLevels {
  double relRmse, warnRelRmse, outlierFraction, p99Rel;
  Verdict judge(const DiffStats& d) const;
};

// A named GPU-vs-CPU tolerance, with the reason for its size (each technique's row names one).
struct Tolerance {
  float relRmse;          // sqrt(mean |a-b|^2) / sqrt(mean |b|^2)
  float outlierFraction;  // share of pixels allowed over 2% relative error (silhouette pixels)
  const char* reason;
  // 99th percentile of the per-pixel relative error: catches a systematic error in a dim region
  // that relRmse, weighted by energy, cannot see.
  float p99Rel = 1e-3f;
  // The levels the rule applies: these, warning at half relRmse.
  FailLevels levels() const { return {relRmse, 0.5 * relRmse, outlierFraction, p99Rel}; }
  Verdict accepts(const DiffStats& d) const { return levels().judge(d); }
};

// False-colour map (Turbo, Mikhailov 2019) of log10 of the relative error r above, from 10^lo
// to 10^hi, with a scale bar along the bottom rows (left = 10^lo, right = 10^hi). Display-space
// RGB. With a mask, pixels outside it are dark grey (not measured).
Image errorHeatmap(const Image& a, const Image& b, float log10Lo = -5.0f, float log10Hi = 0.0f,
                   const PixelMask* mask = nullptr);
glm::vec3 turbo(float x);  // x in [0, 1]

}  // namespace shadelab
