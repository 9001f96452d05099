// The basis recurrence that evalBasis, evaluate and the windows' band sums share (sh.h's fast
// path); not for use outside src/sh/.
#pragma once
#include <cmath>

namespace shadelab::sh::detail {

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

}  // namespace shadelab::sh::detail
