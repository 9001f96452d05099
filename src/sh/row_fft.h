// A lat-long row's azimuthal sums sum_i L_i cos(m phi_i), sum_i L_i sin(m phi_i) (sh/project.h's
// Azimuthal::DirectDouble and ::Fft); not for use outside src/sh/.
#pragma once
#include <eigen3/unsupported/Eigen/FFT>

#include <complex>
#include <vector>

#include <glm/glm.hpp>

namespace shadelab::sh::detail {

// The azimuth of column i is phi_0 + step i, step = +-2 pi / w (the map's columns are equally
// spaced; worldFromMap turns about the pole, a mirror flips the sign).
struct Azimuths {
  double phi0 = 0, step = 0;
};
Azimuths azimuths(int w, const glm::mat3& worldFromMap);

// The sums table of one row: k = 0 -> m 0; odd k -> cos m; even k -> sin m, per channel.
void rowSumsDouble(const float* rgb, int w, int order, const Azimuths& az, double* out);

// The same by a real FFT: X_m = sum_i L_i e^{-2 pi i m i / w}; with phi_i = phi_0 + s 2 pi i / w,
// sum_i L_i e^{i m phi_i} = e^{i m phi_0} (s < 0 ? X_m : conj(X_m)).
struct RowFft {
  Eigen::FFT<double> fft;
  std::vector<double> in;
  std::vector<std::complex<double>> spectrum;
  RowFft() { fft.SetFlag(Eigen::FFT<double>::HalfSpectrum); }
  void sums(const float* rgb, int w, int order, const Azimuths& az, double* out);
};

}  // namespace shadelab::sh::detail
