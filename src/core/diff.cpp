#include "core/diff.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace shadelab {

static double refFloor(const Image& b) {
  double s = 0;
  for (const glm::vec3& p : b.pixels) s += double(glm::dot(p, p));
  return 0.01 * std::sqrt(s / std::max<size_t>(b.pixels.size(), 1)) + 1e-12;
}

DiffStats diffImages(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) + " image with a " +
                std::to_string(b.width) + "x" + std::to_string(b.height) + " one");
  DiffStats d;
  d.pixels = a.pixels.size();
  const double floor = refFloor(b);
  double se = 0, sr = 0;
  std::vector<double> rel(d.pixels);
  size_t outliers = 0;
  for (size_t i = 0; i < d.pixels; ++i) {
    const glm::vec3 pa = a.pixels[i], pb = b.pixels[i];
    if (!std::isfinite(pa.x) || !std::isfinite(pa.y) || !std::isfinite(pa.z)) {
      ++d.nonFinite;
      rel[i] = INFINITY;
      ++outliers;
      continue;
    }
    const double e = glm::length(glm::dvec3(pa) - glm::dvec3(pb));
    se += e * e;
    sr += double(glm::dot(pb, pb));
    if (e > d.maxAbs) {
      d.maxAbs = e;
      d.maxX = int(i % a.width);
      d.maxY = int(i / a.width);
    }
    rel[i] = e / (glm::length(glm::dvec3(pb)) + floor);
    if (rel[i] > kOutlierRelError) ++outliers;
  }
  const size_t n = std::max<size_t>(d.pixels, 1);
  d.refRms = std::sqrt(sr / n);
  d.rmse = d.nonFinite ? INFINITY : std::sqrt(se / n);
  d.relRmse = d.nonFinite ? INFINITY : d.rmse / (std::sqrt(sr / n) + 1e-30);
  d.outlierFraction = double(outliers) / n;
  if (!rel.empty()) {
    const size_t k = std::min(rel.size() - 1, size_t(0.99 * rel.size()));
    std::nth_element(rel.begin(), rel.begin() + k, rel.end());
    d.p99Rel = rel[k];
  }
  return d;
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

Image errorHeatmap(const Image& a, const Image& b, float lo, float hi) {
  diffImages(a, b);  // size check
  const double floor = refFloor(b);
  const int bar = std::max(4, a.height / 40);
  Image out(a.width, a.height + bar);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const glm::vec3 pa = a.at(x, y), pb = b.at(x, y);
      const bool finite = std::isfinite(pa.x) && std::isfinite(pa.y) && std::isfinite(pa.z);
      const double rel = glm::length(glm::dvec3(pa) - glm::dvec3(pb)) / (glm::length(glm::dvec3(pb)) + floor);
      // Non-finite pixels are magenta: no colour of the scale.
      out.at(x, y) = finite ? turbo(float((std::log10(std::max(rel, 1e-30)) - lo) / (hi - lo))) : glm::vec3(1, 0, 1);
    }
  for (int y = a.height; y < a.height + bar; ++y)
    for (int x = 0; x < a.width; ++x) out.at(x, y) = turbo(float(x) / std::max(1, a.width - 1));
  return out;
}

}  // namespace shadelab
