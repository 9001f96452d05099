// The reference of both glossy chains (glossy-cube, glossy-map; not a technique): the convolution
// over every texel of the environment (the equirect map) with the same lobe of exponent
// `exponent` around the reflected direction, normalised by the lobe's own sum, times
// `reflectance`: the brute force's sums (prefilter.h: bruteForce, the slow check), made by SH or
// the texels' cone tree within a stated bound (LobeConvolution). Exact for a texel-constant source up to that; quality q sums the bilinear source on a
// sqrt(q) x finer grid, so q = 1 against 4 measures the texel discretisation.
#pragma once
#include <memory>
#include <vector>

#include "glossy/prefilter.h"
#include "scene/direction_tree.h"
#include "technique/technique.h"

namespace shadelab::glossy {

// The tree's bound on the sums' error, relative to the pixel's own sums: far below the texel
// discretisation that the reference's own error measures (2e-4 on city at the defaults).
constexpr double kLobeTreeTolerance = 2e-5;

// The lobe as a function of c = axis . d, with its derivatives and a bound on the third, for
// lobeSum (scene/direction_tree.h).
struct LobeOfCosine {
  Lobe lobe;
  double e, cut;
  LobeOfCosine(Lobe l, double exponent) : lobe(l), e(exponent), cut(lobeCutCos(l, exponent)) {}
  double value(double c) const { return lobeWeight(lobe, c, e); }
  double d1(double c) const;
  double d2(double c) const;
  double maxThird(double c0, double c1) const;
};

// The texels of an equirect map as a cone tree (direction, L dw, dw).
DirectionTree equirectTree(const Image& equirect);
// sum L k dw / sum k dw about axis, from the tree (the brute force's answer within the tolerance).
glm::dvec3 lobeMean(const DirectionTree& t, glm::dvec3 axis, Lobe l, double e, double relTol = kLobeTreeTolerance);

// The lobe's Funk-Hecke factors lambda_l = 2 pi int_cut^1 k(t) P_l(t) dt, l = 0 .. n - 1, so that
// k(r . d) = sum_l lambda_l sum_m Y_lm(r) Y_lm(d) (the series of the lobe the brute force sums).
std::vector<double> lobeLegendre(Lobe l, double e, int n);
// The fewest bands whose series' tail, sum_{l >= order} |lambda_l| (2l + 1) / 4 pi, is within
// kLobeShTail of lambda_0 (lambda: lobeLegendre's, to l = 255), or 0 when order 64
// (sh::kMaxProjectOrder) does not reach it.
constexpr double kLobeShTail = 1e-7;
int lobeShOrder(const std::vector<double>& lambda);

// sum_i L_i k(r . d_i) dw_i / sum_i k(r . d_i) dw_i over an equirect map's texels, r in the
// map's frame: the brute force's sums in another order. A lobe broad enough for SH to order 64
// is the map's texel-centre projection (sh::project, the same sums) times lambda_l, evaluated at
// r (Funk-Hecke), within kLobeShTail of the map's whole flux; a sharper one is the cone tree's
// lobeSum within kLobeTreeTolerance. A small map (at most kSmallMap texels) is summed whole.
class LobeConvolution {
 public:
  static constexpr size_t kSmallMap = 16384;
  LobeConvolution(const Image& equirect, Lobe l, double e);
  glm::dvec3 operator()(glm::dvec3 r) const;
  int shOrder() const { return order_; }  // 0: the tree or the texels

 private:
  Lobe lobe_;
  double e_;
  int order_ = 0;
  std::vector<double> sh_;  // per coefficient: lambda_l times the map's R, G, B and its solid angle
  DirectionTree tree_;
  Source small_;
};

// A lobe narrower than a few texels (sigma = 1/sqrt(e) under 2 texels at quality 1): its integral
// over the bilinear map, the limit the texel sums converge to as quality refines them, by
// quadrature over the lobe itself (rho graded geometrically from sigma / 4, 8 Gauss-Legendre nodes a
// piece; 32 azimuths; both times sqrt(quality)). Texel-centre sums would miss such a lobe: on an
// 8 x 4 map at e = 1e5 no centre lies within its 1e-9 cut.
class LobeQuadrature {
 public:
  LobeQuadrature(const Image& map, Lobe l, double e, int quality);
  glm::dvec3 operator()(glm::dvec3 r) const;
  static bool needed(const Image& map, double e, int quality);

 private:
  Texture2D map_;
  std::vector<double> rho_, weight_;  // radial nodes and k(cos rho) sin(rho) drho
  int azimuths_ = 32;
};

inline CpuShader glossyReference(const ShadeInputs& in, Lobe lobe) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const double e = in.params.real("exponent");
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  const Image& base = in.env.map.levels[0];
  if (LobeQuadrature::needed(base, e, in.referenceQuality)) {
    const auto quad = std::make_shared<const LobeQuadrature>(base, lobe, e, in.referenceQuality);
    return [=](const Surface& s) {
      const glm::dvec3 r = glm::normalize(glm::dvec3(envFromWorld * glm::reflect(-s.view, s.normal)));
      return f0 * glm::vec3((*quad)(r));
    };
  }
  const auto conv = std::make_shared<const LobeConvolution>(bilinearUpsample(in.env.map, referenceUpsampling(in.referenceQuality)), lobe, e);
  return [=](const Surface& s) {
    const glm::dvec3 r = glm::normalize(glm::dvec3(envFromWorld * glm::reflect(-s.view, s.normal)));
    return f0 * glm::vec3((*conv)(r));
  };
}

}  // namespace shadelab::glossy
