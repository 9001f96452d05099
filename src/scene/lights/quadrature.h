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
void piecewise(double lo, double hi, std::initializer_list<double> breaks, const GaussLegendre& rule, F&& f,
               glm::dvec3& acc) {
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

}  // namespace shadelab::light_quadrature
