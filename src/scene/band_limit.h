// A band-limited environment: the map replaced by its SH reconstruction of order L (bands
// 0..L-1), optionally windowed (Hann, Lanczos; Sloan 2008), so that the background and every
// mirror, on both render paths, show the same band-limited radiance and its ringing.
#pragma once
#include <string>

#include "scene/environment.h"
#include "sh/sh.h"
#include "sh/ringing_window.h"

namespace shadelab {

// The config's [environment] (config/config.h reads it).
struct EnvironmentSettings {
  std::string file;        // resolved: relative to the config file, or to the cwd for flags
  float rotation = 0.0f;   // degrees about rotationAxis
  glm::vec3 rotationAxis{0, 1, 0};  // environment.rotation_axis (any non-zero vector)
  float exposure = 0.0f;   // EV: scales the radiance the techniques see
  // Band-limited: 0 the map as is, else its SH reconstruction
  // of this order (1..64) with the window, for the background and every technique.
  int shOrder = 0;
  sh::Window shWindow = sh::Window::None;
};

// Projects env's map (exact texel solid angles, sh::project), windows the coefficients, and
// returns a lat-long map of height max(128, 16 order) (the reconstruction is smooth: 16 rows per
// band) holding sum_lm w_l L_lm Y_lm at each texel centre. Negative radiance (ringing below
// zero) is kept in `negativeTexels` and clamped to 0, as every loaded map's negative texels are.
struct BandLimited {
  Image map;
  int negativeTexels = 0;
  double gridError = 0;  // gridError(map, the windowed coefficients)
};
BandLimited bandLimitedMap(const Image& latlong, int order, sh::Window window);
// The grid's own error: the relative RMSE of map's bilinear lookup (level 0) against the exact
// sum of c at 4096 Fibonacci directions (where the sum is non-negative: clamped texels excepted).
// Up to 3e-3 at 16 rows a band on the shipped maps (kBandLimitGridErrorBound); stated by loadEnvironment and `shadelab list`.
double gridError(const Image& map, const sh::Coeffs& c);
// The bound `shadelab list` states for that grid error: the worst over city, studio and sunrise
// at orders 2 to 64, measured by tests/test_band_limit.cpp, which fails if a map exceeds it.
inline constexpr double kBandLimitGridErrorBound = 3e-3;  // measured worst: 2.8e-3

// The config's environment: loaded, rotated, exposed, then band-limited when sh_order > 0.
Environment loadEnvironment(const EnvironmentSettings& s);

}  // namespace shadelab
