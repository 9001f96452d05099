#include "sh/sh.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/error.h"
#include "sh/recurrence.h"

namespace shadelab::sh {

extern const char* const kConvention =
    "real orthonormal SH, no Condon-Shortley phase (Ramamoorthi & Hanrahan 2001), index l(l+1)+m, "
    "SH axes (x, y, z) = lab (z, x, y) with SH z = lab up +Y";

namespace {
constexpr double kPi = conv::kPiD;
using detail::forEachBasis;
}  // namespace

void checkOrder(int order) {
  if (order < 1 || order > kMaxOrder)
    throw Error("SH order " + std::to_string(order) + " out of range [1, " + std::to_string(kMaxOrder) + "]");
}

void evalBasis(int order, glm::vec3 dir, float* out) {
  const glm::vec3 d = toShAxes(dir);
  forEachBasis<float>(order, d.x, d.y, d.z, [&](int l, int m, float v) { out[index(l, m)] = v; });
}

void evalBasis(int order, glm::dvec3 dir, double* out) {
  const glm::dvec3 d = toShAxes(glm::normalize(dir));
  forEachBasis<double>(order, d.x, d.y, d.z, [&](int l, int m, double v) { out[index(l, m)] = v; });
}

glm::vec3 evaluateFloat(const glm::vec3* c, int order, glm::vec3 dir) {
  const glm::vec3 d = toShAxes(dir);
  glm::vec3 e(0.0f);
  forEachBasis<float>(order, d.x, d.y, d.z, [&](int l, int m, float v) { e += c[index(l, m)] * v; });
  return e;
}

glm::dvec3 evaluate(const Coeffs& c, glm::dvec3 dir) {
  const int order = orderOf(c);
  const glm::dvec3 d = toShAxes(glm::normalize(dir));
  glm::dvec3 e(0.0);
  forEachBasis<double>(order, d.x, d.y, d.z, [&](int l, int m, double v) { e += c[index(l, m)] * v; });
  return e;
}

// P_l^m(x) without the Condon-Shortley phase, as libstdc++'s std::assoc_legendre; libc++ (the
// browser build's) has no C++17 special functions, so there the textbook recurrence in m, then l
// (Press et al., Numerical Recipes 6.8).
static double assocLegendre(unsigned l, unsigned m, double x) {
#if defined(__GLIBCXX__)
  return std::assoc_legendre(l, m, x);
#else
  double pmm = 1, f = 1;
  const double s = std::sqrt((1 - x) * (1 + x));
  for (unsigned i = 1; i <= m; ++i) pmm *= f * s, f += 2;
  if (l == m) return pmm;
  double pm1 = x * (2 * m + 1) * pmm;
  for (unsigned k = m + 2; k <= l; ++k) {
    const double p = (x * (2 * k - 1) * pm1 - (k + m - 1) * pmm) / (k - m);
    pmm = pm1, pm1 = p;
  }
  return pm1;
#endif
}

double basisReference(int l, int m, glm::dvec3 dir) {
  const glm::dvec3 d = toShAxes(glm::normalize(dir));
  const double theta = std::acos(std::clamp(d.z, -1.0, 1.0)), phi = std::atan2(d.y, d.x);
  const int am = std::abs(m);
  const double k = std::sqrt((2 * l + 1) / (4 * kPi) * std::exp(std::lgamma(l - am + 1.0) - std::lgamma(l + am + 1.0)));
  const double p = assocLegendre(unsigned(l), unsigned(am), std::cos(theta));
  if (m == 0) return k * p;
  return std::sqrt(2.0) * k * p * (m > 0 ? std::cos(am * phi) : std::sin(am * phi));
}

int orderOf(const Coeffs& c) {
  const int order = int(std::lround(std::sqrt(double(c.size()))));
  if (order < 1 || size_t(order * order) != c.size())
    throw Error("SH: " + std::to_string(c.size()) + " coefficients is not a square number");
  return order;
}

double clampedCosineA(int l) {
  if (l == 0) return kPi;
  if (l == 1) return 2 * kPi / 3;
  if (l % 2) return 0.0;
  // 2 pi (-1)^(l/2+1) / ((l+2)(l-1)) * l! / (2^l ((l/2)!)^2)
  const double f = std::exp(std::lgamma(l + 1.0) - l * std::log(2.0) - 2 * std::lgamma(l / 2 + 1.0));
  return 2 * kPi * ((l / 2) % 2 ? 1.0 : -1.0) / ((l + 2.0) * (l - 1.0)) * f;
}

std::vector<glm::dvec3> powerSpectrum(const Coeffs& c) {
  const int order = orderOf(c);
  std::vector<glm::dvec3> p(order, glm::dvec3(0.0));
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) p[l] += c[index(l, m)] * c[index(l, m)];
  return p;
}

std::vector<glm::vec3> rhMatrix(const Coeffs& L) {
  if (orderOf(L) < 3) throw Error("the R&H 2001 matrix needs order >= 3");
  // c1..c5 from A_l and K_l^m exactly (the paper prints them to 6 digits).
  const double a1 = clampedCosineA(1), a2 = clampedCosineA(2);
  const double c1 = a2 * std::sqrt(15 / (4 * kPi)) / 2, c2 = a1 * std::sqrt(3 / (4 * kPi)) / 2;
  const double c3 = 3 * a2 * std::sqrt(5 / (16 * kPi)), c4 = kPi / std::sqrt(4 * kPi), c5 = a2 * std::sqrt(5 / (16 * kPi));
  auto at = [&](int l, int m) { return L[index(l, m)]; };
  const glm::dvec3 m[16] = {
      c1 * at(2, 2),  c1 * at(2, -2),  c1 * at(2, 1),  c2 * at(1, 1),
      c1 * at(2, -2), -c1 * at(2, 2),  c1 * at(2, -1), c2 * at(1, -1),
      c1 * at(2, 1),  c1 * at(2, -1),  c3 * at(2, 0),  c2 * at(1, 0),
      c2 * at(1, 1),  c2 * at(1, -1),  c2 * at(1, 0),  c4 * at(0, 0) - c5 * at(2, 0)};
  std::vector<glm::vec3> out;
  for (const glm::dvec3& v : m) out.emplace_back(v);
  return out;
}

glm::vec3 rhIrradiance(const std::vector<glm::vec3>& m, glm::vec3 d) {
  const glm::vec4 x(d, 1.0f);
  glm::vec3 e(0.0f);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) e += (x[i] * x[j]) * m[size_t(i * 4 + j)];
  return e;
}

}  // namespace shadelab::sh
