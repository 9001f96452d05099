#include "scene/band_limit.h"

#include <cmath>
#include <cstdio>

#include "mapping/equirect.h"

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
    std::vector<float> q(n);
    sh::evalBasis(order, glm::vec3(0.0f, float(y), float(st)), q.data());
    std::vector<glm::dvec3> a(order, glm::dvec3(0)), b(order, glm::dvec3(0));
    for (int l = 0; l < order; ++l)
      for (int m = 0; m <= l; ++m) {
        a[m] += c[sh::index(l, m)] * double(q[sh::index(l, m)]);
        if (m > 0) b[m] += c[sh::index(l, -m)] * double(q[sh::index(l, m)]);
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
  return out;
}

Environment loadEnvironment(const EnvironmentSettings& s) {
  Environment env = loadEnvironment(s.file, s.rotation, s.exposure);
  if (s.shOrder <= 0) return env;
  const BandLimited b = bandLimitedMap(env.map.levels[0], s.shOrder, s.shWindow);
  if (b.negativeTexels > 0)
    std::fprintf(stderr, "%s: SH order %d (%s window): %d texels of negative radiance (ringing) shown as 0\n",
                 s.file.c_str(), s.shOrder, sh::windowName(s.shWindow), b.negativeTexels);
  Environment out = makeEnvironment(b.map, s.rotation, 0.0f, s.file + " (SH order " + std::to_string(s.shOrder) + ", " + sh::windowName(s.shWindow) + ")");
  out.exposureEV = s.exposure;  // already applied to the source
  return out;
}

}  // namespace shadelab
