#include "sh/ringing_window.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/error.h"
#include "sh/recurrence.h"

namespace shadelab::sh {

namespace {
constexpr double kPi = conv::kPiD;
using detail::forEachBasis;
}  // namespace

Window parseWindow(const std::string& name) {
  if (name == "none") return Window::None;
  if (name == "hann") return Window::Hann;
  if (name == "lanczos") return Window::Lanczos;
  if (name == "deringed") return Window::Deringed;
  throw Error("unknown SH window '" + name + "' (known: none, hann, lanczos, deringed)");
}

const char* windowName(Window w) {
  switch (w) {
    case Window::None: return "none";
    case Window::Hann: return "hann";
    case Window::Lanczos: return "lanczos";
    case Window::Deringed: return "deringed";
  }
  return "?";
}

double windowFactor(Window w, int l, int order) {
  if (w == Window::Deringed) throw Error("the deringed window depends on the coefficients: use sh::windowFactors");
  if (l == 0 || w == Window::None) return 1.0;
  const double x = kPi * l / order;
  return w == Window::Hann ? 0.5 * (1.0 + std::cos(x)) : std::sin(x) / x;
}

double laplacianWindowFactor(int l, double lambda) {
  const double ll = double(l) * (l + 1);
  return 1.0 / (1.0 + lambda * ll * ll);
}

namespace {

// The irradiance sum split by band, S_l(n) = A_l sum_m L_lm Y_lm(n), at a set of directions:
// E(n) = sum_l w_l S_l(n) for any window w, in order * 3 multiply-adds a direction.
struct BandSums {
  int order = 0;
  std::vector<glm::dvec3> s;  // direction-major, `order` per direction
  void add(const Coeffs& radiance, glm::dvec3 dir) {
    const glm::dvec3 d = toShAxes(glm::normalize(dir));
    const size_t at = s.size();
    s.resize(at + order, glm::dvec3(0.0));
    forEachBasis<double>(order, d.x, d.y, d.z, [&](int l, int m, double v) {
      s[at + l] += clampedCosineA(l) * v * radiance[index(l, m)];
    });
  }
  size_t count() const { return s.size() / order; }
  glm::dvec3 at(size_t k, const std::vector<double>& w) const {
    glm::dvec3 e(0.0);
    for (int l = 0; l < order; ++l) e += w[l] * s[k * order + l];
    return e;
  }
};

double minComponent(glm::dvec3 v) { return std::min({v.x, v.y, v.z}); }

glm::dvec3 irradianceAt(const Coeffs& radiance, const std::vector<double>& w, glm::dvec3 dir) {
  BandSums b{orderOf(radiance), {}};
  b.add(radiance, dir);
  return b.at(0, w);
}

// Fibonacci lattice: n directions spread evenly over the sphere (lab axes).
std::vector<glm::dvec3> fibonacciDirections(int n) {
  std::vector<glm::dvec3> d;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(std::max(0.0, 1.0 - y * y)), phi = golden * i;
    d.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
  }
  return d;
}

// A local minimum of channel c of the windowed irradiance near `start`: pattern search on the
// sphere in the start's tangent plane, the step halved when no neighbour is lower.
glm::dvec3 descend(const Coeffs& radiance, const std::vector<double>& w, glm::dvec3 start, int c) {
  glm::dvec3 p = glm::normalize(start);
  double best = irradianceAt(radiance, w, p)[c], h = 0.05;
  while (h > 1e-7) {
    const glm::dvec3 t = glm::normalize(glm::cross(p, std::abs(p.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0)));
    const glm::dvec3 b = glm::cross(p, t);
    bool moved = false;
    for (const glm::dvec3 step : {t, -t, b, -b}) {
      const glm::dvec3 q = glm::normalize(p + h * step);
      const double v = irradianceAt(radiance, w, q)[c];
      if (v < best) best = v, p = q, moved = true;
    }
    if (!moved) h *= 0.5;
  }
  return p;
}

std::vector<double> laplacianFactors(int order, double lambda) {
  std::vector<double> w(order);
  for (int l = 0; l < order; ++l) w[l] = laplacianWindowFactor(l, lambda);
  return w;
}

// The lowest value over the set, and for each channel the directions of its lowest few.
double lowest(const BandSums& b, const std::vector<double>& w, std::vector<std::pair<double, size_t>>* worst = nullptr, int c = 0) {
  double lo = 1e300;
  for (size_t k = 0; k < b.count(); ++k) {
    const glm::dvec3 e = b.at(k, w);
    lo = std::min(lo, minComponent(e));
    if (worst) worst->push_back({e[c], k});
  }
  return lo;
}

}  // namespace

glm::dvec3 minimumIrradiance(const Coeffs& radiance, const std::vector<double>& factors) {
  const std::vector<glm::dvec3> dirs = fibonacciDirections(4096);
  BandSums b{orderOf(radiance), {}};
  for (const glm::dvec3& d : dirs) b.add(radiance, d);
  glm::dvec3 out(1e300);
  for (int c = 0; c < 3; ++c) {
    std::vector<std::pair<double, size_t>> worst;
    lowest(b, factors, &worst, c);
    std::partial_sort(worst.begin(), worst.begin() + 8, worst.end());
    for (int i = 0; i < 8; ++i)
      out[c] = std::min(out[c], irradianceAt(radiance, factors, descend(radiance, factors, dirs[worst[i].second], c))[c]);
  }
  return out;
}

double deringLambda(const Coeffs& radiance) {
  const int order = orderOf(radiance);
  if (order < 2) return 0.0;
  std::vector<glm::dvec3> dirs = fibonacciDirections(4096);
  BandSums b{order, {}};
  for (const glm::dvec3& d : dirs) b.add(radiance, d);
  // The search set grows by the refined minima until the set's answer holds off it too.
  double lo = 0.0, hi = 0.0;
  for (int round = 0; round < 6; ++round) {
    if (lowest(b, laplacianFactors(order, hi)) < 0) {
      lo = hi;
      hi = std::max(hi * 2, 1e-8);
      while (lowest(b, laplacianFactors(order, hi)) < 0) {
        lo = hi, hi *= 2;
        // lambda -> infinity leaves band 0: E = pi L_00 Y_00 >= 0 for a non-negative map.
        if (hi > 1e12) throw Error("SH deringing: the mean irradiance is negative, no window makes it non-negative");
      }
      while (hi > 1.001 * lo && hi - lo > 1e-14) {
        const double mid = lo > 0 ? std::sqrt(lo * hi) : hi / 2;
        (lowest(b, laplacianFactors(order, mid)) < 0 ? lo : hi) = mid;
      }
    }
    // Refine each channel's lowest few at hi; any still negative joins the set.
    const std::vector<double> w = laplacianFactors(order, hi);
    bool holds = true;
    for (int c = 0; c < 3; ++c) {
      std::vector<std::pair<double, size_t>> worst;
      lowest(b, w, &worst, c);
      std::partial_sort(worst.begin(), worst.begin() + 8, worst.end());
      for (int i = 0; i < 8; ++i) {
        const glm::dvec3 p = descend(radiance, w, dirs[worst[i].second], c);
        if (irradianceAt(radiance, w, p)[c] < 0) b.add(radiance, p), dirs.push_back(p), holds = false;
      }
    }
    if (holds) return hi;
  }
  return hi;
}

std::vector<double> windowFactors(const Coeffs& radiance, Window w) {
  const int order = orderOf(radiance);
  if (w == Window::Deringed) return laplacianFactors(order, deringLambda(radiance));
  std::vector<double> f(order);
  for (int l = 0; l < order; ++l) f[l] = windowFactor(w, l, order);
  return f;
}

Coeffs applyFactors(const Coeffs& c, const std::vector<double>& factors) {
  const int order = orderOf(c);
  SHADELAB_ASSERT(int(factors.size()) == order, "sh::applyFactors: one factor per band");
  Coeffs out(c);
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) out[index(l, m)] *= factors[l];
  return out;
}

Coeffs applyWindow(const Coeffs& c, Window w) { return applyFactors(c, windowFactors(c, w)); }

Coeffs irradianceCoeffs(const Coeffs& radiance, Window w) {
  const int order = orderOf(radiance);
  const std::vector<double> f = windowFactors(radiance, w);
  Coeffs out(radiance);
  for (int l = 0; l < order; ++l)
    for (int m = -l; m <= l; ++m) out[index(l, m)] *= clampedCosineA(l) * f[l];
  return out;
}

}  // namespace shadelab::sh
