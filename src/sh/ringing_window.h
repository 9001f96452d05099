// Windows against SH ringing (Sloan 2008, 2017): per-band factors, deringing, and the
// irradiance coefficients A_l w_l L_lm they give (sh/sh.h).
#pragma once
#include <string>
#include <vector>

#include "sh/sh.h"

namespace shadelab::sh {

// Deringed (Sloan 2017, "Deringing Spherical Harmonics"): the Laplacian window of Sloan 2008,
// w_l = 1 / (1 + lambda l^2 (l+1)^2), with the smallest lambda >= 0 that keeps the irradiance
// sum A_l w_l L_lm Y_lm non-negative in every direction and channel: it depends on the
// coefficients (deringLambda), so its factors come from windowFactors(), not windowFactor().
enum class Window { None = 0, Hann = 1, Lanczos = 2, Deringed = 3 };
Window parseWindow(const std::string& name);  // none | hann | lanczos | deringed; throws Error otherwise
const char* windowName(Window w);
// Per-band factor for an order-`order` expansion (Sloan 2008): Hann (1 + cos(pi l / order)) / 2,
// Lanczos sinc(pi l / order); band 0 is always 1, so the white furnace is kept. Not for
// Deringed (an Error: its factors need the coefficients).
double windowFactor(Window w, int l, int order);
// The Laplacian window's factor for band l at lambda.
double laplacianWindowFactor(int l, double lambda);
// The smallest lambda (to a relative 1e-3, rounded up) for which the irradiance of `radiance`
// windowed by laplacianWindowFactor is >= 0 at every direction of a dense set (4096 Fibonacci
// directions, each negative minimum refined by a local descent): 0 when it is non-negative as it is.
double deringLambda(const Coeffs& radiance);
// The lowest irradiance sum A_l w_l L_lm Y_lm over the same search (per channel), for tests.
glm::dvec3 minimumIrradiance(const Coeffs& radiance, const std::vector<double>& factors);
// Every band's factor for these coefficients (Deringed: deringLambda's window).
std::vector<double> windowFactors(const Coeffs& radiance, Window w);
Coeffs applyWindow(const Coeffs& c, Window w);
Coeffs applyFactors(const Coeffs& c, const std::vector<double>& factors);
// Irradiance coefficients A_l w_l L_lm.
Coeffs irradianceCoeffs(const Coeffs& radiance, Window w);

}  // namespace shadelab::sh
