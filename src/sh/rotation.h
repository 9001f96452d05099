// Rotation matrices of real spherical harmonics (sh/sh.h's convention) to order kMaxProjectOrder,
// in double, by the Ivanic & Ruedenberg recurrence: band l from band l-1 and band 1. No GL.
//
// A rotation R (lab axes, proper) turns a function f into f'(d) = f(R^T d); its coefficients
// turn by a block-diagonal matrix, c'_l = D^l(R) c_l, each block (2l+1) x (2l+1) orthogonal. Band 1
// is R itself: (Y_1^-1, Y_1^0, Y_1^1) = 0.488603 (lab x, y, z). D(R1 R2) = D(R1) D(R2).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/image.h"
#include "sh/sh.h"

namespace shadelab::sh {

class Rotation {
 public:
  // Ivanic & Ruedenberg, "Rotation Matrices for Real Spherical Harmonics. Direct Determination
  // by Recursion", J. Phys. Chem. 100 (1996) 6342, with the corrections of J. Phys. Chem. A 102
  // (1998) 9099. r must be a rotation (orthonormal to 1e-5, det +1; an Error otherwise; a float
  // matrix is made orthonormal in double first); order 1..kMaxProjectOrder.
  Rotation(const glm::dmat3& r, int order);
  int order() const { return order_; }
  // D^l(m, n), m and n in -l..l.
  double at(int l, int m, int n) const { return bands_[l][size_t(m + l) * (2 * l + 1) + (n + l)]; }
  // c' = D c for coefficients of this order or lower (higher bands: an Error).
  Coeffs apply(const Coeffs& c) const;

 private:
  int order_;
  std::vector<std::vector<double>> bands_;  // row-major (m + l)(2l + 1) + (n + l)
};

// The same rotation of coefficients about the SH pole (lab +Y) by `angle` radians
// (right-handed), in closed form: c'_lm = cos(m a) c_lm - sin(m a) c_l-m, c'_l-m = sin(m a) c_lm + cos(m a) c_l-m (m > 0).
Coeffs rotateAboutPole(const Coeffs& c, double angle);
// A right-handed rotation by `angle` radians about `axis` (normalised here; a zero axis: an Error).
glm::dmat3 axisAngle(glm::dvec3 axis, double angle);
// The projection of latlong turned by worldFromMap (any rotation), every texel's basis by the
// double recurrence at its rotated centre: what rotating the coefficients must reproduce. Slow
// (order^2 a texel): tests and the benchmark.
Coeffs projectRotated(const Image& latlong, int order, const glm::dmat3& worldFromMap);

}  // namespace shadelab::sh
