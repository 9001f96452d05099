// T(n.v, s) = int f_s(l, v) (n.l)+ dl for the normalised specular lobes of ambient reflectance
// (RTR 4th ed. §10.6): Phong (Lafortune & Willems 1994), (s + 2)/(2 pi) (r.l)^s about
// r = reflect(-v, n), and Blinn-Phong, (s + 8)/(8 pi) (n.h)^s, h = normalize(l + v). n = +z,
// v in the xz plane at n.v = cosV in [0, 1]; s >= 0.
#pragma once

#include <cstddef>
#include <vector>

namespace shadelab::irradiance {

// In the lobe's polar coordinates (alpha about its axis, beta the azimuth, t0 in the plane of n
// and v) the integrand is A + B cos beta (Phong: n.d) or a quadratic in it (Blinn-Phong:
// n.l (v.h) with n.l = 2 (n.h)(v.h) - n.v), clipped where n.l < 0: one interval |beta| < beta0,
// integrated in closed form. What is left is a 1D integral over c = cos alpha, split where the
// clipping starts and ends (the cap first touches the horizon, then loses it): the pieces
// outside are polynomials in c (closed form), the one between has a square-root kink at each
// end. That piece is c = lo + (hi - lo)(1 - cos theta) / 2 (the kinks analytic in theta),
// theta cut geometrically towards both ends (2^-10 of a half at the finest, for the weight
// c^s's peak and the thin layers where n.v -> 0), Gauss-Legendre nodes a cut; cuts where c^s is
// under 1e-18 of its peak are left out. Measured against lobeIntegralMidpoint in
// tests/test_irradiance.cpp.
struct LobeQuadrature {
  explicit LobeQuadrature(int nodes);  // Gauss-Legendre nodes a cut
  size_t perCut;
  std::vector<double> cutTopSin2;          // sin^2(theta / 2) at each cut's upper end
  std::vector<double> sin2, cos2, weight;  // each node's sin^2, cos^2 (theta / 2); weight with dc / dtheta / (hi - lo)
};
double phongLobeIntegral(double cosV, double s, const LobeQuadrature& q);
double blinnPhongLobeIntegral(double cosV, double s, const LobeQuadrature& q);

// The slow check: a midpoint grid of n x 2n in (u, beta), u = 1 - cos^(s + 1) alpha (the
// lobe's importance sampling), about the lobe's axis; it converges slowly (the clipping's kinks).
double lobeIntegralMidpoint(bool blinn, double cosV, double s, int n);

}  // namespace shadelab::irradiance
