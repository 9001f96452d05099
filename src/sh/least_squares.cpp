#include "sh/least_squares.h"

#include <cmath>

#include "core/error.h"

namespace shadelab::sh {

Coeffs fitLeastSquares(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& values,
                       const std::vector<double>& weights, int order) {
  checkOrder(order);
  const int k = coeffCount(order);
  if (dirs.size() != values.size() || dirs.size() != weights.size())
    throw Error("SH least squares: directions, values and weights differ in number");
  // Normal equations (B^T W B) c = B^T W b.
  std::vector<double> a(size_t(k) * k, 0.0);
  std::vector<glm::dvec3> rhs(k, glm::dvec3(0.0));
  std::vector<float> y(k);
  for (size_t s = 0; s < dirs.size(); ++s) {
    evalBasis(order, glm::normalize(dirs[s]), y.data());
    for (int i = 0; i < k; ++i) {
      rhs[i] += weights[s] * double(y[i]) * glm::dvec3(values[s]);
      for (int j = 0; j <= i; ++j) a[size_t(i) * k + j] += weights[s] * double(y[i]) * y[j];
    }
  }
  // Cholesky A = L L^T in the lower triangle.
  for (int j = 0; j < k; ++j) {
    double d = a[size_t(j) * k + j];
    for (int p = 0; p < j; ++p) d -= a[size_t(j) * k + p] * a[size_t(j) * k + p];
    if (!(d > 1e-12 * (1.0 + a[size_t(j) * k + j])))
      throw Error("SH least squares: " + std::to_string(dirs.size()) + " samples do not determine " +
                  std::to_string(k) + " coefficients");
    d = std::sqrt(d);
    a[size_t(j) * k + j] = d;
    for (int i = j + 1; i < k; ++i) {
      double v = a[size_t(i) * k + j];
      for (int p = 0; p < j; ++p) v -= a[size_t(i) * k + p] * a[size_t(j) * k + p];
      a[size_t(i) * k + j] = v / d;
    }
  }
  Coeffs c(rhs);
  for (int i = 0; i < k; ++i) {  // L z = rhs
    for (int p = 0; p < i; ++p) c[i] -= a[size_t(i) * k + p] * c[p];
    c[i] /= a[size_t(i) * k + i];
  }
  for (int i = k - 1; i >= 0; --i) {  // L^T c = z
    for (int p = i + 1; p < k; ++p) c[i] -= a[size_t(p) * k + i] * c[p];
    c[i] /= a[size_t(i) * k + i];
  }
  return c;
}

}  // namespace shadelab::sh
