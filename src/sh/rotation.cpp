#include "sh/rotation.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "mapping/equirect.h"

namespace shadelab::sh {

namespace {

// The recurrence is written, as Ivanic & Ruedenberg write it, for real SH with the
// Condon-Shortley phase: its band 1 in (y, z, x)_sh = lab (x, y, z) order carries the signs
// (-1, 1, -1). Ours has no phase: D^l(m, n) = (-1)^(m+n) D_cs^l(m, n), applied at the end.
// In long double (x87 extended, 64-bit mantissa) and rounded once at the end: in double the
// recurrence's rounding grows with l, to 1.5e-11 in D D^T - I at l = 63 for a general rotation.
using Real = long double;
struct Bands {
  std::vector<std::vector<Real>>& b;
  Real at(int l, int m, int n) const { return b[l][size_t(m + l) * (2 * l + 1) + (n + l)]; }
  // Ivanic & Ruedenberg's P (eq. 8.1, corrected): band 1's row i against band l-1's row a.
  Real p(int i, int a, int bb, int l) const {
    if (bb == l) return at(1, i, 1) * at(l - 1, a, l - 1) - at(1, i, -1) * at(l - 1, a, -l + 1);
    if (bb == -l) return at(1, i, 1) * at(l - 1, a, -l + 1) + at(1, i, -1) * at(l - 1, a, l - 1);
    return at(1, i, 0) * at(l - 1, a, bb);
  }
  Real u(int m, int n, int l) const { return p(0, m, n, l); }
  Real v(int m, int n, int l) const {
    if (m == 0) return p(1, 1, n, l) + p(-1, -1, n, l);
    if (m > 0) return m == 1 ? std::sqrt(Real(2)) * p(1, 0, n, l) : p(1, m - 1, n, l) - p(-1, -m + 1, n, l);
    return m == -1 ? std::sqrt(Real(2)) * p(-1, 0, n, l) : p(1, m + 1, n, l) + p(-1, -m - 1, n, l);
  }
  Real w(int m, int n, int l) const {
    if (m > 0) return p(1, m + 1, n, l) + p(-1, -m - 1, n, l);
    return p(1, m - 1, n, l) - p(-1, -m + 1, n, l);
  }
};

}  // namespace

Rotation::Rotation(const glm::dmat3& given, int order) : order_(order) {
  if (order < 1 || order > kMaxProjectOrder)
    throw Error("SH rotation: order " + std::to_string(order) + " out of range [1, " + std::to_string(kMaxProjectOrder) + "]");
  const glm::dmat3 e = glm::transpose(given) * given - glm::dmat3(1.0);
  double off = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) off = std::max(off, std::abs(e[i][j]));
  if (!(off < 1e-5) || !(glm::determinant(given) > 0))
    throw Error("SH rotation: the matrix is not a rotation (|R^T R - I| = " + std::to_string(off) + ", det " +
                std::to_string(glm::determinant(given)) + ")");
  // A float matrix (a map's turn) is orthonormal to ~1e-7: made exactly so in double
  // (Gram-Schmidt on the columns), so that every band stays orthogonal to rounding.
  glm::dmat3 r = given;
  if (off > 1e-14) {
    r[0] = glm::normalize(r[0]);
    r[1] = glm::normalize(r[1] - glm::dot(r[1], r[0]) * r[0]);
    r[2] = glm::cross(r[0], r[1]);
  }
  bands_.resize(order);
  bands_[0] = {1.0};
  if (order == 1) return;
  std::vector<std::vector<Real>> bands(order);
  bands[0] = {1};
  // Band 1 with the phase: rows and columns m = -1, 0, 1 are lab x, y, z; glm is column-major.
  const Real s[3] = {-1, 1, -1};
  bands[1].resize(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) bands[1][i * 3 + j] = s[i] * s[j] * Real(r[j][i]);
  Bands b{bands};
  for (int l = 2; l < order; ++l) {
    const int size = 2 * l + 1;
    bands[l].assign(size_t(size) * size, 0);
    for (int m = -l; m <= l; ++m)
      for (int n = -l; n <= l; ++n) {
        // Ivanic & Ruedenberg eq. 8.1 (Table 1's u, v, w), the corrected d terms.
        const Real d = m == 0 ? 1 : 0, am = std::abs(m);
        const Real denom = std::abs(n) == l ? Real(2 * l) * (2 * l - 1) : Real(l + n) * (l - n);
        const Real uc = std::sqrt(Real(l + m) * (l - m) / denom);
        const Real vc = Real(0.5) * std::sqrt((1 + d) * (l + am - 1) * (l + am) / denom) * (1 - 2 * d);
        const Real wc = Real(-0.5) * std::sqrt((l - am - 1) * (l - am) / denom) * (1 - d);
        Real x = 0;
        if (uc != 0) x += uc * b.u(m, n, l);
        if (vc != 0) x += vc * b.v(m, n, l);
        if (wc != 0) x += wc * b.w(m, n, l);
        bands[l][size_t(m + l) * size + (n + l)] = x;
      }
  }
  // Into this lab's convention (no Condon-Shortley phase), rounded to double.
  for (int l = 1; l < order; ++l) {
    bands_[l].resize(bands[l].size());
    for (int m = -l; m <= l; ++m)
      for (int n = -l; n <= l; ++n) {
        const size_t k = size_t(m + l) * (2 * l + 1) + (n + l);
        bands_[l][k] = double((m + n) % 2 ? -bands[l][k] : bands[l][k]);
      }
  }
}

Coeffs Rotation::apply(const Coeffs& c) const {
  const int order = orderOf(c);
  if (order > order_)
    throw Error("SH rotation of order " + std::to_string(order_) + " applied to order " + std::to_string(order));
  Coeffs out(c.size(), glm::dvec3(0.0));
  for (int l = 0; l < order; ++l) {
    const int size = 2 * l + 1;
    const double* d = bands_[l].data();
    for (int m = 0; m < size; ++m) {
      glm::dvec3 s(0.0);
      for (int n = 0; n < size; ++n) s += d[size_t(m) * size + n] * c[size_t(l * l + n)];
      out[size_t(l * l + m)] = s;
    }
  }
  return out;
}

Coeffs rotateAboutPole(const Coeffs& c, double angle) {
  const int order = orderOf(c);
  Coeffs out(c);
  for (int l = 1; l < order; ++l)
    for (int m = 1; m <= l; ++m) {
      const double cm = std::cos(m * angle), sm = std::sin(m * angle);
      const glm::dvec3 a = c[index(l, m)], b = c[index(l, -m)];
      out[index(l, m)] = cm * a - sm * b;
      out[index(l, -m)] = sm * a + cm * b;
    }
  return out;
}

glm::dmat3 axisAngle(glm::dvec3 axis, double angle) {
  const double len = glm::length(axis);
  if (!(len > 1e-12) || !std::isfinite(len)) throw Error("a rotation axis must be a non-zero finite vector");
  const glm::dvec3 a = axis / len;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  // Rodrigues: R = c I + s [a]x + t a a^T, columns.
  return glm::dmat3(glm::dvec3(c + t * a.x * a.x, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y),
                    glm::dvec3(t * a.x * a.y - s * a.z, c + t * a.y * a.y, t * a.y * a.z + s * a.x),
                    glm::dvec3(t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, c + t * a.z * a.z));
}

Coeffs projectRotated(const Image& img, int order, const glm::dmat3& worldFromMap) {
  Coeffs out(coeffCount(order), glm::dvec3(0.0));
#pragma omp parallel
  {
    Coeffs local(out.size(), glm::dvec3(0.0));
    std::vector<double> y(out.size());
#pragma omp for schedule(static)
    for (int j = 0; j < img.height; ++j) {
      const double dw = mapping::equirectTexelSolidAngle(j, img.width, img.height);
      for (int i = 0; i < img.width; ++i) {
        const glm::dvec3 d = worldFromMap * glm::dvec3(mapping::equirectUvToDir({(i + 0.5f) / img.width, (j + 0.5f) / img.height}));
        const glm::dvec3 l = glm::dvec3(img.at(i, j)) * dw;
        evalBasis(order, d, y.data());
        for (size_t k = 0; k < y.size(); ++k) local[k] += y[k] * l;
      }
    }
#pragma omp critical
    for (size_t k = 0; k < out.size(); ++k) out[k] += local[k];
  }
  return out;
}

}  // namespace shadelab::sh
