#include "sh/project.h"

#include <cmath>
#include <memory>

#include "core/conventions.h"
#include "core/error.h"
#include "mapping/equirect.h"
#include "sh/rotation.h"
#include "sh/row_fft.h"
#include "sh/row_kernels.h"

namespace shadelab::sh {

namespace {
constexpr double kPi = conv::kPiD;
using namespace detail;
}  // namespace

const char* azimuthalName(Azimuthal a) {
  switch (a) {
    case Azimuthal::Auto: return "auto";
    case Azimuthal::Direct: return "direct";
    case Azimuthal::DirectDouble: return "direct-double";
    case Azimuthal::Fft: return "fft";
  }
  return "?";
}

// Measured (report/sh_bench.cpp, one thread, CPU time, this lab's AMD EPYC): with the folded
// AVX-512 sums the float direct path stays ahead of the FFT (KISS FFT in double, ~O(w log w) per
// row and channel) through order 64 on 1024x512 (10.5 against 16.5 ms) and 4096x2048 (164
// against 247 ms), so Auto keeps it to kMaxProjectOrder there. The 8-lane builds do each
// multiply-add at half the rate: from about order 48 the FFT is ahead (estimated from those
// figures).
int fftCrossoverOrder(int /*width*/) { return rowKernels().lanes == 16 ? kMaxProjectOrder + 1 : 48; }

Coeffs project(const Image& img, int order, const glm::mat3& worldFromMap, Azimuthal how) {
  if (order < 1 || order > kMaxProjectOrder)
    throw Error("SH order " + std::to_string(order) + " out of range [1, " + std::to_string(kMaxProjectOrder) + "]");
  // A turn that moves the pole (an axis other than +Y): the separable sums need the pole fixed,
  // so project in the map's frame and rotate the coefficients (sh/rotation.h), exact to rounding.
  if (glm::length(worldFromMap * glm::vec3(0, 1, 0) - glm::vec3(0, 1, 0)) > 1e-6f)
    return Rotation(glm::dmat3(worldFromMap), order).apply(project(img, order, glm::mat3(1.0f), how));
  const int w = img.width, h = img.height, nm = 2 * order - 1;
  if (how == Azimuthal::Auto) how = order >= fftCrossoverOrder(w) ? Azimuthal::Fft : Azimuthal::Direct;
  if (how == Azimuthal::Fft && order > w / 2)
    throw Error("SH order " + std::to_string(order) + " needs a map wider than " + std::to_string(2 * order) + " texels");
  const Azimuths az = azimuths(w, worldFromMap);
  // The folded float sums need the half-turn pair of every column: an even width (every 2:1
  // map has one); an odd one takes the double sums.
  if (how == Azimuthal::Direct && w % 2) how = Azimuthal::DirectDouble;
  // Direct: for the columns of half a row, cos(m phi), sin(m phi) in float, repeated over the
  // three channels; even m first (m = 0 a table of ones), then odd m. cos and sin of m phi by
  // the angle-addition recurrence in double from one cos, sin per column (m ulps at most).
  const int half = w / 2, n = 3 * half, evenTables = 1 + 2 * ((order - 1) / 2), oddTables = nm - evenTables;
  std::vector<float> trig;
  std::vector<int> slot;  // table position -> rowSum's k (0: m 0; 2m - 1: cos m; 2m: sin m)
  if (how == Azimuthal::Direct) {
    slot.push_back(0);
    for (int m = 2; m < order; m += 2) slot.push_back(2 * m - 1), slot.push_back(2 * m);
    for (int m = 1; m < order; m += 2) slot.push_back(2 * m - 1), slot.push_back(2 * m);
    std::vector<int> tableOf(nm);
    for (int t = 0; t < nm; ++t) tableOf[slot[t]] = t;
    trig.resize(size_t(nm) * n);
    for (int i = 0; i < half; ++i) {
      const double phi = az.phi0 + az.step * i, c1 = std::cos(phi), s1 = std::sin(phi);
      double cm = 1, sm = 0;
      for (int m = 0; m < order; ++m) {
        if (m > 0) {
          const double c = cm * c1 - sm * s1;
          sm = sm * c1 + cm * s1;
          cm = c;
        }
        for (int k : {m == 0 ? 0 : 2 * m - 1, m == 0 ? -1 : 2 * m}) {
          if (k < 0) continue;
          float* t = &trig[size_t(tableOf[k]) * n + 3 * size_t(i)];
          t[0] = t[1] = t[2] = float(k == 0 ? 1.0 : k % 2 ? cm : sm);
        }
      }
    }
  }
  // The Legendre recurrence's factors (forEachBasis's), once per call rather than per row.
  std::vector<double> ra, rb, rmm(order, 1.0);
  for (int m = 1; m < order; ++m) rmm[m] = std::sqrt(double(2 * m + 1) / double(2 * m));
  for (int m = 0; m < order; ++m)
    for (int l = m + 2; l < order; ++l) {
      ra.push_back(std::sqrt(double(4 * l * l - 1) / double(l * l - m * m)));
      rb.push_back(std::sqrt(double((l - 1) * (l - 1) - m * m) / double(4 * (l - 1) * (l - 1) - 1)));
    }
  const RowKernels& kernels = rowKernels();
  Coeffs out(coeffCount(order), glm::dvec3(0.0));
#pragma omp parallel
  {
    Coeffs local(out.size(), glm::dvec3(0.0));
    std::vector<double> rowSum(size_t(nm) * 3), folded(size_t(nm) * 3);
    std::unique_ptr<RowFft> fft = how == Azimuthal::Fft ? std::make_unique<RowFft>() : nullptr;
#pragma omp for schedule(static)
    for (int j = 0; j < h; ++j) {
      const float* row = &img.pixels[size_t(j) * w].x;
      if (how == Azimuthal::Direct) {
        kernels.sums(row, trig.data(), n, evenTables, oddTables, folded.data());
        for (int t = 0; t < nm; ++t)
          for (int c = 0; c < 3; ++c) rowSum[size_t(slot[t]) * 3 + c] = folded[size_t(t) * 3 + c];
      } else if (how == Azimuthal::Fft) {
        fft->sums(row, w, order, az, rowSum.data());
      } else {
        rowSumsDouble(row, w, order, az, rowSum.data());
      }
      const double theta = (j + 0.5) * kPi / h, dw = mapping::equirectTexelSolidAngle(j, w, h);
      // The row's Legendre factors: forEachBasis's recurrence at (x, y, z) = (sin theta, 0,
      // cos theta), Pbar_l^m sin^m theta (times sqrt2 for m > 0), with the factors above.
      const double x = std::sin(theta), z = std::cos(theta), sqrt2 = 1.41421356237309505;
      double pmm = 0.282094791773878143, xm = 1;  // Pbar_0^0, sin^m theta
      size_t q = 0;
      for (int m = 0; m < order; ++m) {
        if (m > 0) pmm *= rmm[m], xm *= x;
        const double* cs = &rowSum[size_t(m == 0 ? 0 : 2 * m - 1) * 3];
        const double* sn = &rowSum[size_t(2 * m) * 3];
        const glm::dvec3 cv(cs[0], cs[1], cs[2]), sv = m > 0 ? glm::dvec3(sn[0], sn[1], sn[2]) : glm::dvec3(0.0);
        const double f = dw * xm * (m > 0 ? sqrt2 : 1.0);
        double p2 = 0, p1 = pmm;
        for (int l = m; l < order; ++l) {
          double p;
          if (l == m) p = pmm;
          else if (l == m + 1) p = std::sqrt(double(2 * m + 3)) * z * pmm;
          else p = ra[q] * (z * p1 - rb[q] * p2), ++q;
          if (l > m) p2 = p1, p1 = p;
          local[index(l, m)] += f * p * cv;
          if (m > 0) local[index(l, -m)] += f * p * sv;
        }
      }
    }
#pragma omp critical
    for (size_t i = 0; i < out.size(); ++i) out[i] += local[i];
  }
  return out;
}

double streamSum(const Image& img) {
  const RowKernels& kernels = rowKernels();
  double total = 0;
#pragma omp parallel for reduction(+ : total) schedule(static)
  for (int j = 0; j < img.height; ++j) total += kernels.stream(&img.pixels[size_t(j) * img.width].x, 3 * img.width);
  return total;
}

Coeffs projectReference(const Image& img, int order, const glm::mat3& worldFromMap) {
  checkOrder(order);
  Coeffs out(coeffCount(order), glm::dvec3(0.0));
  for (int j = 0; j < img.height; ++j) {
    const double dw = mapping::equirectTexelSolidAngle(j, img.width, img.height);
    for (int i = 0; i < img.width; ++i) {
      const glm::dvec3 d = worldFromMap * mapping::equirectUvToDir({(i + 0.5f) / img.width, (j + 0.5f) / img.height});
      for (int l = 0; l < order; ++l)
        for (int m = -l; m <= l; ++m) out[index(l, m)] += dw * basisReference(l, m, d) * glm::dvec3(img.at(i, j));
    }
  }
  return out;
}

}  // namespace shadelab::sh
