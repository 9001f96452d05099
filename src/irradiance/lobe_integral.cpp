#include "irradiance/lobe_integral.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "scene/lights.h"

namespace shadelab::irradiance {

constexpr int kLevelsCut = 10;  // the finest cut of theta: pi/2 2^-10 from each end

LobeQuadrature::LobeQuadrature(int nodes) : perCut(size_t(nodes)) {
  const GaussLegendre rule(nodes);
  const double half = 0.5 * conv::kPiD;
  std::vector<double> cuts = {0.0};
  for (int k = kLevelsCut; k >= 1; --k) cuts.push_back(half * std::ldexp(1.0, -k));
  cuts.push_back(half);
  for (int k = 1; k <= kLevelsCut; ++k) cuts.push_back(conv::kPiD - half * std::ldexp(1.0, -k));
  cuts.push_back(conv::kPiD);
  for (size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double a = cuts[p], b = cuts[p + 1], top = std::sin(0.5 * b);
    cutTopSin2.push_back(top * top);
    for (int i = 0; i < nodes; ++i) {
      const double th = 0.5 * (a + b) + 0.5 * (b - a) * rule.x[i], sh = std::sin(0.5 * th), ch = std::cos(0.5 * th);
      // dc = (hi - lo) sin(theta) / 2 dtheta = (hi - lo) sh ch dtheta.
      sin2.push_back(sh * sh), cos2.push_back(ch * ch), weight.push_back(0.5 * (b - a) * rule.w[i] * sh * ch);
    }
  }
}

namespace {

// int_lo^hi c^s f(c, c - lo, hi - c) dc over c = lo + (hi - lo)(1 - cos theta) / 2 (the
// quadrature's nodes); f gets the distances to both ends exactly ((hi - lo) sin^2 and cos^2 of
// theta / 2), so the kinks' square roots lose nothing.
template <class F>
double kinkedPiece(double lo, double hi, double s, const LobeQuadrature& q, F&& f) {
  if (!(hi > lo)) return 0.0;
  const double span = hi - lo;
  // Cuts whose largest c^s is under 1e-18 of hi^s weigh nothing at double precision.
  const double cFloor = s > 0.0 ? hi * std::exp(std::log(1e-18) / s) : 0.0;
  const size_t m = q.perCut;
  double sum = 0.0;
  for (size_t p = 0; p < q.cutTopSin2.size(); ++p) {
    if (lo + span * q.cutTopSin2[p] < cFloor) continue;
    for (size_t i = p * m; i < (p + 1) * m; ++i) {
      const double dLo = span * q.sin2[i], dHi = span * q.cos2[i];
      const double c = dLo < dHi ? lo + dLo : hi - dHi;
      sum += q.weight[i] * span * std::pow(c, s) * f(c, dLo, dHi);
    }
  }
  return sum;
}

// int_a^1 c^p dc.
double powerTail(double a, double p) { return (1.0 - std::pow(a, p + 1.0)) / (p + 1.0); }

}  // namespace

// Phong about r: n.r = n.v = nr, the other component of n in the frame nt = sin theta_v, so
// n.d = c nr + sqrt(1 - c^2) nt cos beta. For c >= nt the whole ring is above the horizon and
// the beta-integral is 2 pi c nr (its c-integral closed form: nr (1 - nt^(s+2)) after the
// normalisation); below, 2 [A beta0 + B sin beta0] with B sin beta0 = sqrt(nt^2 - c^2).
double phongLobeIntegral(double cosV, double s, const LobeQuadrature& q) {
  const double nr = std::clamp(cosV, 0.0, 1.0), nt = std::sqrt(std::max(0.0, 1.0 - nr * nr));
  const double inner = kinkedPiece(0.0, nt, s, q, [&](double c, double, double dHi) {
    const double b = std::sqrt(std::max(0.0, 1.0 - c * c)) * nt;
    const double beta0 = b > 0.0 ? std::acos(std::clamp(-c * nr / b, -1.0, 1.0)) : 0.5 * conv::kPiD;
    return 2.0 * (c * nr * beta0 + std::sqrt(dHi * (nt + c)));
  });
  return nr * (1.0 - std::pow(nt, s + 2.0)) + (s + 2.0) / (2.0 * conv::kPiD) * inner;
}

// Blinn-Phong about n in h = c n + sqrt(1 - c^2)(cos b t0 + sin b t1): v.h = x = A + B cos b
// (A = n.v c, B = sin theta_v sqrt(1 - c^2)) and n.l = 2 c x - n.v, so with dw_l = 4 (v.h) dw_h
// the weight is (2 c x - n.v) x where x > n.v / (2c), i.e. cos b > kappa = (n.v / (2c) - A) / B.
// kappa falls through 1 at c1^2 = (1 - sin theta_v) / 2 and through -1 at c2^2 = (1 + sin
// theta_v) / 2: nothing below c1, the whole ring above c2 (a polynomial in c).
double blinnPhongLobeIntegral(double cosV, double s, const LobeQuadrature& q) {
  const double cv = std::clamp(cosV, 0.0, 1.0), sv = std::sqrt(std::max(0.0, 1.0 - cv * cv));
  const double c1 = std::sqrt(0.5 * (1.0 - sv)), c2 = std::sqrt(0.5 * (1.0 + sv));
  const double middle = kinkedPiece(c1, c2, s, q, [&](double c, double, double) {
    const double a = cv * c, b = sv * std::sqrt(std::max(0.0, 1.0 - c * c));
    const double cs = b > 0.0 ? std::clamp((0.5 * cv / c - a) / b, -1.0, 1.0) : (a > 0.5 * cv / c ? -1.0 : 1.0);
    const double b0 = std::acos(cs), sn = std::sqrt(std::max(0.0, 1.0 - cs * cs));
    const double x1 = 2.0 * (a * b0 + b * sn), x2 = 2.0 * a * a * b0 + 4.0 * a * b * sn + b * b * (b0 + sn * cs);
    return 2.0 * c * x2 - cv * x1;
  });
  // Above c2: 2 pi c [2 n.v^2 c^2 + sin^2 theta_v (1 - c^2) - n.v^2].
  const double top = 2.0 * conv::kPiD * (2.0 * cv * cv * powerTail(c2, s + 3.0) + sv * sv * (powerTail(c2, s + 1.0) - powerTail(c2, s + 3.0)) -
                                         cv * cv * powerTail(c2, s + 1.0));
  return (s + 8.0) / (2.0 * conv::kPiD) * (middle + top);
}

double lobeIntegralMidpoint(bool blinn, double cosV, double s, int n) {
  const glm::dvec3 nrm(0, 0, 1), v(std::sqrt(std::max(0.0, 1 - cosV * cosV)), 0, cosV);
  const glm::dvec3 axis = blinn ? nrm : glm::reflect(-v, nrm);
  // A frame about the lobe axis.
  const glm::dvec3 t0 = glm::normalize(std::abs(axis.x) < 0.9 ? glm::cross(axis, glm::dvec3(1, 0, 0)) : glm::cross(axis, glm::dvec3(0, 1, 0)));
  const glm::dvec3 t1 = glm::cross(axis, t0);
  double sum = 0;
  for (int a = 0; a < n; ++a) {
    const double c = std::pow(1.0 - (a + 0.5) / n, 1.0 / (s + 1)), sn = std::sqrt(std::max(0.0, 1 - c * c));
    for (int b = 0; b < 2 * n; ++b) {
      const double beta = 2.0 * conv::kPiD * (b + 0.5) / (2 * n);
      const glm::dvec3 d = c * axis + sn * (std::cos(beta) * t0 + std::sin(beta) * t1);
      if (!blinn) sum += std::max(0.0, d.z);
      else sum += std::max(0.0, glm::dot(glm::reflect(-v, d), nrm)) * std::max(0.0, glm::dot(v, d));
    }
  }
  return (blinn ? (s + 8) : (s + 2)) / (s + 1) * sum / (2.0 * n * n);
}

}  // namespace shadelab::irradiance
