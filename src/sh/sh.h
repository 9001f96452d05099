// Real spherical harmonics of any order: the basis and its evaluation, the clamped cosine's zonal
// coefficients, the power spectrum and the R&H matrix. No GL. Beside it, one header a concept:
// sh/project.h (a lat-long map's projection: the SIMD row kernels and the FFT behind it),
// sh/least_squares.h (a fit to samples), sh/ringing_window.h (windows and deringing), sh/rotation.h.
//
// Convention (named in every output, kConvention): real, orthonormal on the unit sphere, NO
// Condon-Shortley phase (Ramamoorthi & Hanrahan 2001, Sloan 2008 "Stupid SH Tricks" without the
// (-1)^m), index i = l(l+1) + m, bands l = 0 .. order-1 (order 3 = "SH9"):
//   Y_l^m = sqrt2 K_l^m cos(m phi) P_l^m(cos theta)   (m > 0)
//   Y_l^0 = K_l^0 P_l(cos theta)
//   Y_l^m = sqrt2 K_l^|m| sin(|m| phi) P_l^|m|(cos theta)   (m < 0),  K_l^m = sqrt((2l+1)/4pi (l-m)!/(l+m)!)
// SH axes (x, y, z) = lab (z, x, y): the SH pole z is the lab's up +Y, a proper rotation, so
// (Y_1^-1, Y_1^0, Y_1^1) = 0.488603 (y, z, x)_sh = 0.488603 (lab x, lab y, lab z).
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace shadelab::sh {

inline constexpr int kMaxOrder = 32;  // bands 0..31; the float recurrence is fine this far
inline constexpr int kMaxProjectOrder = 64;  // project(): the Legendre factors are in double
extern const char* const kConvention;

inline int coeffCount(int order) { return order * order; }
inline int index(int l, int m) { return l * (l + 1) + m; }
// Lab direction -> SH axes (x, y, z)_sh = (lab z, lab x, lab y).
inline glm::dvec3 toShAxes(glm::dvec3 d) { return {d.z, d.x, d.y}; }
inline glm::vec3 toShAxes(glm::vec3 d) { return {d.z, d.x, d.y}; }

using Coeffs = std::vector<glm::dvec3>;  // RGB per coefficient, index(l, m)
void checkOrder(int order);  // throws Error outside [1, kMaxOrder]

// Fast path: fully normalised associated-Legendre recurrence times Re/Im (x + iy)^m, in float,
// no trigonometry (the same code as glsl/inspect/sh_basis.glsl). dir: unit, lab axes.
void evalBasis(int order, glm::vec3 dir, float* out);
// The same recurrence in double, to kMaxProjectOrder (dir normalised here).
void evalBasis(int order, glm::dvec3 dir, double* out);
// sum_i c_i Y_i(dir) with that recurrence, float; twin of shEvaluate() in the GLSL.
glm::vec3 evaluateFloat(const glm::vec3* c, int order, glm::vec3 dir);
// Slow reference: std::assoc_legendre (no Condon-Shortley phase in libstdc++) and factorials
// through lgamma, double, with theta and phi from acos/atan2.
double basisReference(int l, int m, glm::dvec3 dir);
glm::dvec3 evaluate(const Coeffs& c, glm::dvec3 dir);  // sum c_i Y_i(dir), the recurrence in double

// Clamped-cosine zonal coefficients A_l (Ramamoorthi & Hanrahan 2001, eq. 8): E_lm = A_l L_lm.
double clampedCosineA(int l);

// Power per band per channel: sum over m of c_lm^2 (unchanged by rotations and sign conventions).
std::vector<glm::dvec3> powerSpectrum(const Coeffs& c);

// The R&H 2001 nine-coefficient irradiance as E = n^T M n, n = (x, y, z, 1) in SH axes (eq. 12),
// from (windowed) radiance coefficients of order >= 3; M row-major, symmetric, RGB per entry.
std::vector<glm::vec3> rhMatrix(const Coeffs& radiance);
// That irradiance at the unit normal d in SH axes (toShAxes): n^T M n, n = (d, 1) (eq. 12).
// Twin of rhIrradiance() in glsl/sh/sh.glsl.
glm::vec3 rhIrradiance(const std::vector<glm::vec3>& m, glm::vec3 d);

int orderOf(const Coeffs& c);  // sqrt(size); throws Error unless a square

}  // namespace shadelab::sh
