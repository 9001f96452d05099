#include "core/diff.h"

#include <cstdio>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace shadelab {

size_t PixelMask::count() const {
  return size_t(std::count_if(on.begin(), on.end(), [](uint8_t m) { return m != 0; }));
}

namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The one set of formulas (docs/measuring.md, "Error figures"), over samples i in [0, n) with use(i).
template <class A, class B, class Use>
DiffStats stats(size_t n, A a, B b, Use use) {
  DiffStats d;
  double sr = 0;
  for (size_t i = 0; i < n; ++i)
    if (use(i)) {
      const glm::dvec3 pb = b(i);
      sr += glm::dot(pb, pb);
      d.peak = std::max(d.peak, glm::length(pb));
      ++d.pixels;
    }
  const size_t count = std::max<size_t>(d.pixels, 1);
  d.refRms = std::sqrt(sr / count);
  const double floor = std::max(kRelFloor * d.refRms, 1e-30);
  double se = 0;
  std::vector<double> rel;
  rel.reserve(d.pixels);
  size_t outliers = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!use(i)) continue;
    const glm::dvec3 pa = a(i), pb = b(i);
    if (!finite(pa)) {
      ++d.nonFinite;
      rel.push_back(INFINITY);
      ++outliers;
      continue;
    }
    const double e = glm::length(pa - pb);
    se += e * e;
    if (e > d.maxAbs) d.maxAbs = e, d.maxX = int(i);
    rel.push_back(e / std::max(glm::length(pb), floor));
    if (rel.back() > kOutlierRelError) ++outliers;
  }
  d.rmse = d.nonFinite ? INFINITY : std::sqrt(se / count);
  d.relRmse = d.nonFinite ? INFINITY : d.rmse / std::max(d.refRms, 1e-30);
  d.maxAbsOverPeak = d.nonFinite ? INFINITY : d.maxAbs / std::max(d.peak, 1e-30);
  d.outlierFraction = double(outliers) / count;
  if (!rel.empty()) {
    const size_t k = std::min(rel.size() - 1, size_t(0.99 * rel.size()));
    std::nth_element(rel.begin(), rel.begin() + k, rel.end());
    d.p99Rel = rel[k];
    d.maxRel = *std::max_element(rel.begin() + k, rel.end());
  }
  return d;
}

void checkSizes(const Image& a, const Image& b, const PixelMask* m) {
  if (a.width != b.width || a.height != b.height)
    throw Error("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) + " image with a " +
                std::to_string(b.width) + "x" + std::to_string(b.height) + " one");
  if (m && (m->width != a.width || m->height != a.height || m->on.size() != a.pixels.size()))
    throw Error("a " + std::to_string(m->width) + "x" + std::to_string(m->height) + " mask for a " +
                std::to_string(a.width) + "x" + std::to_string(a.height) + " image");
}

}  // namespace

DiffStats diffImages(const Image& a, const Image& b, const DiffOptions& o) {
  checkSizes(a, b, o.mask);
  const PixelMask* m = o.mask;
  auto use = [m](size_t i) { return !m || m->on[i] != 0; };
  DiffStats d = stats(
      a.pixels.size(), [&](size_t i) { return glm::dvec3(a.pixels[i]); }, [&](size_t i) { return glm::dvec3(b.pixels[i]); }, use);
  d.masked = m != nullptr;
  if (d.maxX >= 0) d.maxY = d.maxX / a.width, d.maxX %= a.width;
  if (o.display) {
    double s = 0, worst = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      if (!use(i)) continue;
      const glm::vec3 pa = a.pixels[i];
      if (!finite(glm::dvec3(pa))) {
        worst = INFINITY;
        continue;
      }
      const glm::dvec3 da = glm::dvec3(displayTransform(pa, o.display->exposureEV, o.display->tonemap));
      const glm::dvec3 db = glm::dvec3(displayTransform(b.pixels[i], o.display->exposureEV, o.display->tonemap));
      const glm::dvec3 c = 255.0 * (da - db);
      s += glm::dot(c, c);
      n += 3;
      worst = std::max({worst, std::abs(c.x), std::abs(c.y), std::abs(c.z)});
    }
    d.displayRmse = d.nonFinite ? INFINITY : std::sqrt(s / std::max<size_t>(n, 1));
    d.displayMax = worst;
  }
  return d;
}

DiffStats diffValues(std::span<const glm::dvec3> a, std::span<const glm::dvec3> b) {
  if (a.size() != b.size()) throw Error("cannot compare " + std::to_string(a.size()) + " values with " + std::to_string(b.size()));
  return stats(a.size(), [&](size_t i) { return a[i]; }, [&](size_t i) { return b[i]; }, [](size_t) { return true; });
}

DiffStats diffValues(std::span<const glm::vec3> a, std::span<const glm::dvec3> b) {
  if (a.size() != b.size()) throw Error("cannot compare " + std::to_string(a.size()) + " values with " + std::to_string(b.size()));
  return stats(a.size(), [&](size_t i) { return glm::dvec3(a[i]); }, [&](size_t i) { return b[i]; }, [](size_t) { return true; });
}

Verdict FailLevels::judge(const DiffStats& d) const {
  Verdict v;
  auto over = [&](const char* what, double value, double level) {
    char line[96];
    std::snprintf(line, sizeof line, "%s %.2e > %.2e", what, value, level);
    v.reasons.push_back(line);
  };
  if (d.nonFinite > 0) v.reasons.push_back(std::to_string(d.nonFinite) + " non-finite sample(s)");
  if (!(d.relRmse <= relRmse)) over("rel RMSE", d.relRmse, relRmse);
  if (!(d.outlierFraction <= outlierFraction)) over("outlier share", d.outlierFraction, outlierFraction);
  if (!(d.p99Rel <= p99Rel)) over("p99 rel", d.p99Rel, p99Rel);
  if (!v.reasons.empty()) v.code = Verdict::Fail;
  else if (d.relRmse > warnRelRmse) {
    v.code = Verdict::Warn;
    over("rel RMSE (warn)", d.relRmse, warnRelRmse);
  }
  return v;
}

const char* Verdict::name() const { return code == Pass ? "PASS" : code == Warn ? "WARN" : "FAIL"; }

std::string Verdict::why() const {
  if (reasons.empty()) return "within every level";
  std::string s;
  for (const std::string& r : reasons) s += (s.empty() ? "" : "; ") + r;
  return s;
}

// Turbo colormap polynomial fit (Mikhailov 2019, Google AI blog "Turbo").
glm::vec3 turbo(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  const float x2 = x * x, x3 = x2 * x, x4 = x2 * x2, x5 = x4 * x;
  return glm::clamp(glm::vec3(0.13572138f + 4.61539260f * x - 42.66032258f * x2 + 132.13108234f * x3 - 152.94239396f * x4 + 59.28637943f * x5,
                              0.09140261f + 2.19418839f * x + 4.84296658f * x2 - 14.18503333f * x3 + 4.27729857f * x4 + 2.82956604f * x5,
                              0.10667330f + 12.64194608f * x - 60.58204836f * x2 + 110.36276771f * x3 - 89.90310912f * x4 + 27.34824973f * x5),
                    0.0f, 1.0f);
}

Image errorHeatmap(const Image& a, const Image& b, float lo, float hi, const PixelMask* mask) {
  checkSizes(a, b, mask);
  const DiffStats d = diffImages(a, b, DiffOptions{mask, std::nullopt});
  const double floor = std::max(kRelFloor * d.refRms, 1e-30);
  const int bar = std::max(4, a.height / 40);
  Image out(a.width, a.height + bar);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const size_t i = size_t(y) * a.width + x;
      if (mask && !mask->on[i]) {
        out.at(x, y) = glm::vec3(0.12f);  // not measured
        continue;
      }
      const glm::vec3 pa = a.at(x, y), pb = b.at(x, y);
      const bool ok = finite(glm::dvec3(pa));
      const double rel = glm::length(glm::dvec3(pa) - glm::dvec3(pb)) / std::max(glm::length(glm::dvec3(pb)), floor);
      // Non-finite pixels are magenta: no colour of the scale.
      out.at(x, y) = ok ? turbo(float((std::log10(std::max(rel, 1e-30)) - lo) / (hi - lo))) : glm::vec3(1, 0, 1);
    }
  for (int y = a.height; y < a.height + bar; ++y)
    for (int x = 0; x < a.width; ++x) out.at(x, y) = turbo(float(x) / std::max(1, a.width - 1));
  return out;
}

}  // namespace shadelab
