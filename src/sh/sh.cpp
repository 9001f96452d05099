#include "sh/sh.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "mapping/equirect.h"

namespace shadelab::sh {

extern const char* const kConvention =
    "real orthonormal SH, no Condon-Shortley phase (Ramamoorthi & Hanrahan 2001), index l(l+1)+m, "
    "SH axes (x, y, z) = lab (z, x, y) with SH z = lab up +Y";

namespace {
constexpr double kPi = 3.14159265358979323846;

void checkOrder(int order) {
  if (order < 1 || order > kMaxOrder)
    throw Error("SH order " + std::to_string(order) + " out of range [1, " + std::to_string(kMaxOrder) + "]");
}

// Fully normalised associated Legendre functions without sin^m theta (Pbar_l^m = K_l^m P_l^m /
// sin^m): Pbar_m^m = Pbar_{m-1}^{m-1} sqrt((2m+1)/(2m)), Pbar_{m+1}^m = sqrt(2m+3) z Pbar_m^m,
// Pbar_l^m = a (z Pbar_{l-1}^m - b Pbar_{l-2}^m), a = sqrt((4l^2-1)/(l^2-m^2)),
// b = sqrt(((l-1)^2-m^2)/(4(l-1)^2-1)). Calls f(l, m, value * Re/Im (x+iy)^m) per coefficient.
template <class T, class F>
void forEachBasis(int order, T x, T y, T z, F&& f) {
  const T sqrt2 = T(1.41421356237309505);
  T cm = 1, sm = 0;                      // Re, Im of (x + iy)^m
  T pmm = T(0.282094791773878143);       // Pbar_0^0 = 1 / sqrt(4 pi)
  for (int m = 0; m < order; ++m) {
    if (m > 0) {
      const T c = cm * x - sm * y;
      sm = cm * y + sm * x;
      cm = c;
      pmm *= std::sqrt(T(2 * m + 1) / T(2 * m));
    }
    T p2 = 0, p1 = pmm;  // Pbar_{l-2}, Pbar_{l-1}
    for (int l = m; l < order; ++l) {
      T p;
      if (l == m) p = pmm;
      else if (l == m + 1) p = std::sqrt(T(2 * m + 3)) * z * pmm;
      else {
        const T a = std::sqrt(T(4 * l * l - 1) / T(l * l - m * m));
        const T b = std::sqrt(T((l - 1) * (l - 1) - m * m) / T(4 * (l - 1) * (l - 1) - 1));
        p = a * (z * p1 - b * p2);
      }
      if (l > m) p2 = p1, p1 = p;
      if (m == 0) f(l, 0, p);
      else f(l, m, sqrt2 * p * cm), f(l, -m, sqrt2 * p * sm);
    }
  }
}
// Per row: sum over the row of L * trig_k for every table k, per channel. Plain vertical
// multiply-adds over 24 lanes (a multiple of 3, so lanes keep their channel); compiled for
// AVX2 too where the CPU has it (GCC function multiversioning), the scalar-SSE2 build else.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void rowFourierSums(const float* row, const float* trig, int n, int tables, double* out) {
  for (int k = 0; k < tables; ++k) {
    const float* t = trig + size_t(k) * n;
    float acc[24] = {};
    int q = 0;
    for (; q + 24 <= n; q += 24)
      for (int s = 0; s < 24; ++s) acc[s] += row[q + s] * t[q + s];
    for (; q < n; ++q) acc[q % 24] += row[q] * t[q];
    for (int c = 0; c < 3; ++c) {
      double sum = 0;
      for (int lane = c; lane < 24; lane += 3) sum += acc[lane];
      out[k * 3 + c] = sum;
    }
  }
}
}  // namespace

void evalBasis(int order, glm::vec3 dir, float* out) {
  const glm::vec3 d = toShAxes(dir);
  forEachBasis<float>(order, d.x, d.y, d.z, [&](int l, int m, float v) { out[index(l, m)] = v; });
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

double basisReference(int l, int m, glm::dvec3 dir) {
  const glm::dvec3 d = toShAxes(glm::normalize(dir));
  const double theta = std::acos(std::clamp(d.z, -1.0, 1.0)), phi = std::atan2(d.y, d.x);
  const int am = std::abs(m);
  const double k = std::sqrt((2 * l + 1) / (4 * kPi) * std::exp(std::lgamma(l - am + 1.0) - std::lgamma(l + am + 1.0)));
  const double p = std::assoc_legendre(unsigned(l), unsigned(am), std::cos(theta));
  if (m == 0) return k * p;
  return std::sqrt(2.0) * k * p * (m > 0 ? std::cos(am * phi) : std::sin(am * phi));
}

int orderOf(const Coeffs& c) {
  const int order = int(std::lround(std::sqrt(double(c.size()))));
  if (order < 1 || size_t(order * order) != c.size())
    throw Error("SH: " + std::to_string(c.size()) + " coefficients is not a square number");
  return order;
}

Coeffs project(const Image& img, int order, const glm::mat3& worldFromMap) {
  checkOrder(order);
  const int w = img.width, h = img.height, nm = 2 * order - 1;
  // Per column: cos(m phi), sin(m phi) of the SH azimuth in world axes, each repeated over the
  // three channels so that the row sums below are plain vertical multiply-adds.
  std::vector<float> trig(size_t(nm) * 3 * w);
  for (int i = 0; i < w; ++i) {
    const glm::vec3 d = toShAxes(worldFromMap * equirect::equirectUvToDir({(i + 0.5f) / w, 0.5f}));
    const double phi = std::atan2(double(d.y), double(d.x));
    for (int k = 0; k < nm; ++k) {
      const int m = (k + 1) / 2;  // k: 0 -> m 0; odd -> cos m; even -> sin m
      const float v = float(k == 0 ? 1.0 : (k % 2 ? std::cos(m * phi) : std::sin(m * phi)));
      for (int c = 0; c < 3; ++c) trig[(size_t(k) * w + i) * 3 + c] = v;
    }
  }
  Coeffs out(coeffCount(order), glm::dvec3(0.0));
#pragma omp parallel
  {
    Coeffs local(out.size(), glm::dvec3(0.0));
    std::vector<double> rowSum(size_t(nm) * 3);
#pragma omp for schedule(static)
    for (int j = 0; j < h; ++j) {
      rowFourierSums(&img.pixels[size_t(j) * w].x, trig.data(), 3 * w, nm, rowSum.data());
      const double theta = (j + 0.5) * kPi / h, dw = equirect::equirectTexelSolidAngle(j, w, h);
      // The row's Legendre factors: the recurrence at (x, y) = (sin theta, 0) gives
      // Pbar_l^m sin^m theta (times sqrt2 for m > 0) in its cos slot.
      forEachBasis<double>(order, std::sin(theta), 0.0, std::cos(theta), [&](int l, int m, double v) {
        if (m < 0) return;
        const glm::dvec3 cs(rowSum[(m == 0 ? 0 : 2 * m - 1) * 3], rowSum[(m == 0 ? 0 : 2 * m - 1) * 3 + 1],
                            rowSum[(m == 0 ? 0 : 2 * m - 1) * 3 + 2]);
        local[index(l, m)] += dw * v * cs;
        if (m > 0) {
          const glm::dvec3 sn(rowSum[2 * m * 3], rowSum[2 * m * 3 + 1], rowSum[2 * m * 3 + 2]);
          local[index(l, -m)] += dw * v * sn;
        }
      });
    }
#pragma omp critical
    for (size_t i = 0; i < out.size(); ++i) out[i] += local[i];
  }
  return out;
}

Coeffs projectReference(const Image& img, int order, const glm::mat3& worldFromMap) {
  checkOrder(order);
  Coeffs out(coeffCount(order), glm::dvec3(0.0));
  for (int j = 0; j < img.height; ++j) {
    const double dw = equirect::equirectTexelSolidAngle(j, img.width, img.height);
    for (int i = 0; i < img.width; ++i) {
      const glm::dvec3 d = worldFromMap * equirect::equirectUvToDir({(i + 0.5f) / img.width, (j + 0.5f) / img.height});
      for (int l = 0; l < order; ++l)
        for (int m = -l; m <= l; ++m) out[index(l, m)] += dw * basisReference(l, m, d) * glm::dvec3(img.at(i, j));
    }
  }
  return out;
}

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

double clampedCosineA(int l) {
  if (l == 0) return kPi;
  if (l == 1) return 2 * kPi / 3;
  if (l % 2) return 0.0;
  // 2 pi (-1)^(l/2+1) / ((l+2)(l-1)) * l! / (2^l ((l/2)!)^2)
  const double f = std::exp(std::lgamma(l + 1.0) - l * std::log(2.0) - 2 * std::lgamma(l / 2 + 1.0));
  return 2 * kPi * ((l / 2) % 2 ? 1.0 : -1.0) / ((l + 2.0) * (l - 1.0)) * f;
}

Window parseWindow(const std::string& name) {
  if (name == "none") return Window::None;
  if (name == "hann") return Window::Hann;
  if (name == "lanczos") return Window::Lanczos;
  throw Error("unknown SH window '" + name + "' (known: none, hann, lanczos)");
}

const char* windowName(Window w) {
  return w == Window::None ? "none" : w == Window::Hann ? "hann" : "lanczos";
}

double windowFactor(Window w, int l, int order) {
  if (l == 0 || w == Window::None) return 1.0;
  const double x = kPi * l / order;
  return w == Window::Hann ? 0.5 * (1.0 + std::cos(x)) : std::sin(x) / x;
}

Coeffs applyWindow(const Coeffs& c, Window w) {
  const int order = orderOf(c);
  Coeffs out(c);
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) out[index(l, m)] *= windowFactor(w, l, order);
  return out;
}

Coeffs irradianceCoeffs(const Coeffs& radiance, Window w) {
  const int order = orderOf(radiance);
  Coeffs out(radiance);
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) out[index(l, m)] *= clampedCosineA(l) * windowFactor(w, l, order);
  return out;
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

}  // namespace shadelab::sh
