// A lat-long radiance map projected onto the SH basis (sh/sh.h): separable, per row the azimuthal
// sums (SIMD float kernels, double sums or an FFT), then the row's Legendre values.
#pragma once
#include <glm/glm.hpp>

#include "core/image.h"
#include "sh/sh.h"

namespace shadelab::sh {

// How project() forms each row's azimuthal sums sum_i L_i cos(m phi_i), sum_i L_i sin(m phi_i):
//   Direct       : multiply-adds in float on the row folded at half a turn (the even m on
//                  L_i + L_{i+w/2}, the odd m on the difference): 3 (order + 1/2) a texel and 3
//                  adds, vectorised (AVX2 where present); an odd width takes DirectDouble
//   DirectDouble : the same in double (the reference the FFT is tested against)
//   Fft          : one real FFT per row and channel, O(w log w) whatever the order (Eigen's FFT
//                  module, KISS FFT in double); the columns are equally spaced in phi, so the
//                  m-th bin times e^{i m phi_0} is the m-th sum (Rokhlin & Tygert 2005: the
//                  azimuthal half of a fast SH transform)
//   Auto         : Direct below fftCrossoverOrder(width), Fft from there on
enum class Azimuthal { Auto, Direct, DirectDouble, Fft };
const char* azimuthalName(Azimuthal a);
// The order from which the FFT beats the direct sums (measured by report/sh_bench.cpp; above
// kMaxProjectOrder where the direct sums run on AVX-512: Auto is then always Direct).
int fftCrossoverOrder(int width);

// Projection of a lat-long radiance map (mapping/equirect.h) with each texel's exact solid
// angle, midpoint rule. worldFromMap: a rotation about +Y (Environment's), directions in world.
// Separable: per row, the azimuthal sums (above), then the row's Legendre values (double).
// Order 1 .. kMaxProjectOrder.
Coeffs project(const Image& latlong, int order, const glm::mat3& worldFromMap = glm::mat3(1.0f),
               Azimuthal how = Azimuthal::Auto);
// Every float of the map read once and summed (float partial sums per row, double across rows),
// with the same vector code, compiler flags and OpenMP rows as project(): the floor that the
// benchmark holds the projection against ("stream the texels once").
double streamSum(const Image& latlong);
// The same with the reference basis at every texel (slow; tests and the benchmark).
Coeffs projectReference(const Image& latlong, int order, const glm::mat3& worldFromMap = glm::mat3(1.0f));

}  // namespace shadelab::sh
