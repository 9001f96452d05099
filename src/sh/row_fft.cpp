#include "sh/row_fft.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "sh/sh.h"

namespace shadelab::sh::detail {

namespace {
constexpr double kPi = conv::kPiD;
}  // namespace

Azimuths azimuths(int w, const glm::mat3& worldFromMap) {
  auto phi = [&](int i) {
    const glm::dvec3 d = toShAxes(glm::dvec3(worldFromMap * mapping::equirectUvToDir({(i + 0.5f) / w, 0.5f})));
    return std::atan2(d.y, d.x);
  };
  Azimuths a;
  a.phi0 = phi(0);
  double d = phi(1) - a.phi0;
  d -= 2 * kPi * std::round(d / (2 * kPi));
  a.step = (d >= 0 ? 2 : -2) * kPi / w;
  return a;
}

void rowSumsDouble(const float* rgb, int w, int order, const Azimuths& az, double* out) {
  const int nm = 2 * order - 1;
  std::fill(out, out + nm * 3, 0.0);
  for (int i = 0; i < w; ++i) {
    const double phi = az.phi0 + az.step * i;
    const glm::dvec3 L(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
    for (int c = 0; c < 3; ++c) out[c] += L[c];
    for (int m = 1; m < order; ++m) {
      const double cm = std::cos(m * phi), sm = std::sin(m * phi);
      for (int c = 0; c < 3; ++c) out[(2 * m - 1) * 3 + c] += L[c] * cm, out[2 * m * 3 + c] += L[c] * sm;
    }
  }
}

void RowFft::sums(const float* rgb, int w, int order, const Azimuths& az, double* out) {
  in.resize(w);
  spectrum.resize(w / 2 + 1);
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < w; ++i) in[i] = rgb[3 * i + c];
    fft.fwd(spectrum.data(), in.data(), w);
    out[c] = spectrum[0].real();
    for (int m = 1; m < order; ++m) {
      std::complex<double> x = spectrum[m];
      if (az.step > 0) x = std::conj(x);
      const std::complex<double> s = std::polar(1.0, m * az.phi0) * x;
      out[(2 * m - 1) * 3 + c] = s.real();
      out[2 * m * 3 + c] = s.imag();
    }
  }
}

}  // namespace shadelab::sh::detail
