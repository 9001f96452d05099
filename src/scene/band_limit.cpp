#include "scene/band_limit.h"

#include <cmath>
#include <cstdio>

#include "mapping/equirect.h"
#include "sh/project.h"

namespace shadelab {

// Separable: in the map's frame every row has one polar angle (the SH pole is +Y), so per row
// A_m = sum_l c_l,m Q_l,m and B_m = sum_l c_l,-m Q_l,m with Q the basis at phi = 0, and per
// texel L = A_0 + sum_m A_m cos(m phi) + B_m sin(m phi): 2 order - 1 terms, not order^2.
BandLimited bandLimitedMap(const Image& latlong, int order, sh::Window window) {
  const sh::Coeffs c = sh::applyWindow(sh::project(latlong, order), window);
  const int h = std::max(128, 16 * order), w = 2 * h, n = sh::coeffCount(order);
  BandLimited out{Image(w, h), 0};
  std::vector<double> cosT(size_t(w) * order), sinT(size_t(w) * order);
  for (int i = 0; i < w; ++i) {
    const glm::vec3 d = mapping::equirectUvToDir({(i + 0.5f) / w, 0.5f});
    const double phi = std::atan2(double(d.x), double(d.z));  // SH x = lab z, SH y = lab x
    for (int m = 0; m < order; ++m) cosT[size_t(i) * order + m] = std::cos(m * phi), sinT[size_t(i) * order + m] = std::sin(m * phi);
  }
#pragma omp parallel for schedule(dynamic, 4)
  for (int j = 0; j < h; ++j) {
    const double y = mapping::equirectUvToDir({0.5f / w, (j + 0.5f) / h}).y;
    // The basis at phi = 0 (lab (0, cos theta, sin theta)): Q_l,m for m >= 0, in double.
    const double st = std::sqrt(std::max(0.0, 1.0 - y * y));
    std::vector<double> q(n);
    sh::evalBasis(order, glm::dvec3(0.0, y, st), q.data());
    std::vector<glm::dvec3> a(order, glm::dvec3(0)), b(order, glm::dvec3(0));
    for (int l = 0; l < order; ++l)
      for (int m = 0; m <= l; ++m) {
        a[m] += c[sh::index(l, m)] * q[sh::index(l, m)];
        if (m > 0) b[m] += c[sh::index(l, -m)] * q[sh::index(l, m)];
      }
    int negatives = 0;
    for (int i = 0; i < w; ++i) {
      glm::dvec3 v = a[0];
      for (int m = 1; m < order; ++m) v += a[m] * cosT[size_t(i) * order + m] + b[m] * sinT[size_t(i) * order + m];
      if (v.r < 0 || v.g < 0 || v.b < 0) ++negatives;
      out.map.at(i, j) = glm::max(glm::vec3(v), glm::vec3(0.0f));
    }
#pragma omp atomic
    out.negativeTexels += negatives;
  }
  out.gridError = gridError(out.map, c);
  return out;
}

double gridError(const Image& map, const sh::Coeffs& c) {
  // Directions that fall between texel centres: a Fibonacci set, the map's own bilinear lookup
  // (level 0, as the renderers read it near the object) against the exact sum. Texels clamped
  // at 0 (ringing) are left out: there the grid is exact by choice, not by resolution.
  const Texture2D tex = Texture2D::fromImage(map, Wrap::Repeat, Wrap::ClampToEdge, false);
  const int n = 4096;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  double num = 0, den = 0;
#pragma omp parallel for reduction(+ : num, den)
  for (int k = 0; k < n; ++k) {
    const double y = 1.0 - (k + 0.5) * 2.0 / n, r = std::sqrt(1.0 - y * y), phi = golden * k;
    const glm::dvec3 d(r * std::cos(phi), y, r * std::sin(phi));
    const glm::dvec3 exact = sh::evaluate(c, d);
    if (exact.r < 0 || exact.g < 0 || exact.b < 0) continue;
    const glm::dvec3 got(tex.sampleLod(mapping::equirectDirToUv(glm::vec3(d)), 0.0f));
    num += glm::dot(got - exact, got - exact), den += glm::dot(exact, exact);
  }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

Environment loadEnvironment(const EnvironmentSettings& s) {
  Environment env = loadEnvironment(s.file, s.rotation, s.exposure, s.rotationAxis);
  if (s.shOrder <= 0) return env;
  const BandLimited b = bandLimitedMap(env.map.levels[0], s.shOrder, s.shWindow);
  // Stated where it is used: a figure below this says nothing about a technique.
  std::fprintf(stderr, "%s: SH order %d (%s window) rebuilt on a %dx%d grid, read bilinearly: grid error %.2g (relative RMSE against the exact band-limited radiance)\n",
               s.file.c_str(), s.shOrder, sh::windowName(s.shWindow), b.map.width, b.map.height, b.gridError);
  if (b.negativeTexels > 0)
    std::fprintf(stderr, "%s: SH order %d (%s window): %d texels of negative radiance (ringing) shown as 0\n",
                 s.file.c_str(), s.shOrder, sh::windowName(s.shWindow), b.negativeTexels);
  Environment out = makeEnvironment(b.map, s.rotation, 0.0f, s.file + " (SH order " + std::to_string(s.shOrder) + ", " + sh::windowName(s.shWindow) + ")", s.rotationAxis);
  out.exposureEV = s.exposure;  // already applied to the source
  out.gridError = b.gridError;
  out.file = s.file, out.shOrder = s.shOrder, out.shWindow = sh::windowName(s.shWindow);
  return out;
}

}  // namespace shadelab
