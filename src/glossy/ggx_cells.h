// The cuts the GGX brute force (ggxFullIntegral, ggxPrefilterExact) and its tree
// (GgxFullIntegralTree) share: which texels are summed over cells, and how.
#pragma once
#include <algorithm>
#include <cmath>

#include "brdf/ggx_microfacet.h"
#include "glossy/split_sum.h"

namespace shadelab::glossy {

// Where the kernel varies across a texel, the texel is integrated on a quadtree of cells
// (TexelField::refine), each with its exact solid angle and the source's radiance there (radianceAt),
// so the sum stays the exact integral of the source. A cell is cut while it is wider than an
// eighth of the kernel's local width over q: of alpha near the peak, of half the half vector's
// angle theta beyond, where D falls as theta^-4 and so changes by the same 1/(4q) across a cell
// (theta at the cell's nearest point). h turns by up to 1 / |v + l| of l's turn (out of the plane
// of v and l), so a cell spans its extent / |v + l| in h, which grows at grazing v. Texels with
// theta >= (16 q + 1) delta / |v + l| or alpha |v + l| >= 8 q delta need no cut and are summed at
// their centres. On a white environment at n.v = 0.05, roughness 0.2 and 0.3, these cells read
// E_ss 0.004% off; sub-texels of alpha / 4q in a cone of 8 delta about the peak (for alpha < 8
// delta) read it 0.6% off, and 1.1% at quality 4, so an own error would not show that. The
// prefilter's sums on sunrise are within 3e-5 of the cells', in 1/24 to 1/75 of the time at alpha <= 0.01.
// The cells adapt to the kernel, so a lobe far narrower than a texel (roughness 0.02 on an 8 x 4
// map: alpha / 8 is 1/16000 of a texel) is resolved too; a fixed m x m grid capped at 64 read
// it 34% to 99.7% low (tests/test_split_sum.cpp, the small maps).
// The horizon (n.l = 0) cuts a texel the same way: where texels are wider than kHorizonCell / q,
// a texel it crosses is cut until its cells are that small, as a centre on either side would
// take or drop the whole texel (an 8 x 4 map read 2% low at n.v = 0.1 by that).
constexpr double kHorizonCell = 0.02;  // rad: a 512 x 256 map's texel diagonal (0.017) is left whole
struct Peak {
  float coneK2 = 0, alphaLimit2 = 0;  // the two bounds above, squared: theta |v + l|, alpha |v + l|
  float alpha2 = 1;
  float straddle = -1;  // a texel centre this close to the horizon (in n.l) may be cut by it; < 0: never
  double alpha = 1, horizonCell = 0, delta = 0;
  int q = 1;
  // Whether a texel may need cells: sin^2 theta |v + l|^2 and |v + l|^2 at its centre.
  bool fine(float sin2TimesLen2, float len2) const { return sin2TimesLen2 < coneK2 && alpha2 * len2 < alphaLimit2; }
  bool straddles(float cosine) const { return std::abs(cosine) < straddle; }
  // Whether a cell (half angular diagonal `half`) is to be cut: cosine, the kernel's horizon
  // cosine (n.l) at its centre; cosThetaH, n.h there; vPlusL, |v + l| there.
  bool split(double cosine, double cosThetaH, double vPlusL, double half) const {
    if (cosine < -half) return false;  // wholly below the horizon
    if (std::abs(cosine) < half && 2.0 * half > horizonCell) return true;
    const double cellH = std::sqrt(2.0) * half / std::max(vPlusL, 1e-6);  // the cell's side in h (as a texel's)
    return cellH > width(cosThetaH, cellH) / (8.0 * q);
  }
  // The m x m grid a texel of no horizon needs by the same rule (cosThetaH and vPlusL at its
  // centre), or 0 where m would pass kMaxGrid q: the quadtree is cheaper per cell where m is
  // small, and only it resolves a lobe far narrower than a texel.
  int grid(double cosThetaH, double vPlusL) const {
    const double texelH = delta / std::max(vPlusL, 1e-6);
    const double m = std::ceil(texelH / (width(cosThetaH, texelH) / (8.0 * q)));
    return m <= kMaxGrid * q ? std::max(1, int(m)) : 0;
  }
  static constexpr int kMaxGrid = 64;
  // The kernel's local width max(alpha, theta / 2), theta = h's angle from n less `side`
  // (theta_h = acos cosThetaH). Where cosThetaH is above an upper bound on cos(0.99 (2 alpha + side))
  // (cos x <= 1 - x^2 / 2 + x^4 / 24), theta / 2 < alpha by a margin far over acos' rounding, so
  // the answer is alpha without the acos (the same value: most cells near the peak).
  double width(double cosThetaH, double side) const {
    const double x = 0.99 * (2.0 * alpha + side), x2 = x * x;
    if (cosThetaH >= 1.0 - 0.5 * x2 + x2 * x2 * (1.0 / 24.0)) return alpha;
    const double theta = std::max(0.0, std::acos(std::clamp(cosThetaH, -1.0, 1.0)) - side);
    return std::max(alpha, 0.5 * theta);
  }
};
inline Peak peakOf(const TexelField& src, double alpha, int q) {
  const double delta = src.texelAngle(), k = (16.0 * q + 1.0) * delta;
  const double a = std::max(alpha, 1e-6), horizonCell = kHorizonCell / q;
  const float straddle = delta * std::sqrt(2.0) > horizonCell ? float(0.72 * delta) : -1.0f;  // half diagonal, with margin
  return {float(k * k), float(64.0 * q * q * delta * delta), float(a * a), straddle, a, horizonCell, delta, q};
}
// Texel i where the kernel varies across it or the horizon may cut it: summed over its
// m x m sub-texels or its quadtree of cells (Peak), each with its exact solid angle.
inline void addCutTexel(const TexelField& src, const Peak& peak, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double alpha, size_t i,
                 glm::dvec3& radiance, glm::dvec3& e) {
  glm::dvec3 f(0.0), cosine(0.0);
  auto add = [&](glm::dvec3 l, double omega, glm::dvec2 at) {
    const double nl = glm::dot(n, l);
    if (!(nl > 0.0)) return;
    const glm::dvec3 L = src.radianceAt(i, at);
    cosine += omega * nl * L;
    f += omega * nl * ggx::ggxSpecular(n, v, l, f0, alpha) * L;
  };
  const glm::dvec3 l0(src.dx[i], src.dy[i], src.dz[i]), h0 = v + l0;
  const double h0len = glm::length(h0);
  const int m = peak.straddles(float(glm::dot(n, l0))) ? 0 : peak.grid(h0len > 1e-12 ? glm::dot(n, h0) / h0len : 1.0, h0len);
  if (m > 0) src.subdivide(i, m, add);
  else src.refine(i, [&](glm::dvec3 l, double half) {
    const glm::dvec3 h = v + l;
    const double len = glm::length(h);
    return peak.split(glm::dot(n, l), len > 1e-12 ? glm::dot(n, h) / len : 1.0, len, half);
  }, add);
  radiance += f;
  e += cosine;
}

}  // namespace shadelab::glossy
