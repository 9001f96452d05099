// Image differences: the figures `shadelab compare` prints and the false-colour error map.
#pragma once
#include <string>

#include "core/image.h"

namespace shadelab {

struct DiffStats {
  size_t pixels = 0;
  double rmse = 0;        // sqrt(mean over pixels of |a - b|^2), |.| the RGB Euclidean norm
  double relRmse = 0;     // rmse / sqrt(mean |b|^2): b is the reference
  double maxAbs = 0;      // largest |a - b| and where it is
  int maxX = -1, maxY = -1;
  double p99Rel = 0;      // 99th percentile of the per-pixel relative error
  double outlierFraction = 0;  // share of pixels with relative error > kOutlierRelError
  size_t nonFinite = 0;   // pixels of a that are NaN or Inf
  double refRms = 0;      // sqrt(mean |b|^2)
};

// Per-pixel relative error: |a - b| / (|b| + floor), the floor (1% of the reference's RMS
// radiance) keeping black pixels from turning tiny differences into huge ratios.
inline constexpr double kOutlierRelError = 0.02;

// Throws Error when the sizes differ.
DiffStats diffImages(const Image& a, const Image& b);

// False-colour map (Turbo, Mikhailov 2019) of log10 relative error from 10^lo to 10^hi, with a
// scale bar along the bottom rows (left = 10^lo, right = 10^hi). Display-space RGB.
Image errorHeatmap(const Image& a, const Image& b, float log10Lo = -5.0f, float log10Hi = 0.0f);
glm::vec3 turbo(float x);  // x in [0, 1]

}  // namespace shadelab
