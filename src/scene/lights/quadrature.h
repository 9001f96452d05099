// Pieces the light kinds' reference integrations share (src/scene/lights/*.cpp): Gauss-Legendre
// over an interval split where the integrand has a kink, and the visible arc of a ring that the
// horizon cuts. Not a kind.
#pragma once
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "core/conventions.h"
#include "scene/lights.h"

namespace shadelab::light_quadrature {

// A unit vector perpendicular to unit a.
inline glm::dvec3 perpendicular(glm::dvec3 a) {
  const glm::dvec3 h = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(a, h));
}

// Half-width of the visible arc of a ring: points g + rA cos(psi) > 0 for psi in [-w, w].
inline double visibleHalfArc(double g, double rA) {
  if (rA <= 1e-300) return g > 0.0 ? conv::kPiD : 0.0;
  const double c = -g / rA;
  if (c <= -1.0) return conv::kPiD;
  if (c >= 1.0) return 0.0;
  return std::acos(c);
}

// Integrates f over [lo, hi] split at the breakpoints (each piece gets the full rule).
template <class F>
void piecewise(double lo, double hi, const std::vector<double>& breaks, const GaussLegendre& rule, F&& f, glm::dvec3& acc) {
  std::vector<double> cuts{lo};
  for (double b : breaks)
    if (b > lo && b < hi) cuts.push_back(b);
  cuts.push_back(hi);
  std::sort(cuts.begin(), cuts.end());
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double half = 0.5 * (cuts[k + 1] - cuts[k]), mid = 0.5 * (cuts[k + 1] + cuts[k]);
    for (size_t i = 0; i < rule.x.size(); ++i) acc += f(mid + half * rule.x[i]) * (half * rule.w[i]);
  }
}
template <class F>
void piecewise(double lo, double hi, std::initializer_list<double> breaks, const GaussLegendre& rule, F&& f,
               glm::dvec3& acc) {
  piecewise(lo, hi, std::vector<double>(breaks), rule, std::forward<F>(f), acc);
}

// x0 and x0 + w 4^k (and x0 - w 4^k where both sides) for k = 0, 1, ... while inside (lo, hi):
// an integrand steep at scale w about x0 (as h / |x - p|^3 is at p's height above the light) is
// smooth on each piece at that piece's own scale, however small w is against hi - lo. Cut at a
// fixed few multiples of w, a rect 1e-6 m above the floor left its last piece four decades wide
// and the reference 5% off at quality 1 (tests/test_reference_edges.cpp).
inline std::vector<double> gradedBreaks(double x0, double w, double lo, double hi, bool bothSides) {
  std::vector<double> b{x0};
  if (!(w > 0.0)) return b;
  for (double d = w; d < hi - lo; d *= 4.0) {
    if (x0 + d < hi) b.push_back(x0 + d);
    if (bothSides && x0 - d > lo) b.push_back(x0 - d);
  }
  return b;
}

}  // namespace shadelab::light_quadrature
