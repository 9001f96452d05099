// The GGX full integral (ggxFullIntegral, split_sum.h) through a cone tree: ggx-split-sum's
// reference, with the brute force as its slow check.
#pragma once
#include <cstdint>
#include <vector>

#include "glossy/split_sum.h"
#include "scene/direction_tree.h"

namespace shadelab::glossy {

// The same integral through a cone tree over the field's texels (scene/direction_tree.h). A node wholly above the horizon, holding none of the texels
// the brute force cuts and spanning in h at most a third of the kernel's local width (alpha near
// the peak, half h's angle beyond, at most 0.25 rad) is summed by the kernel's second-order Taylor expansion in
// (n.l, v.l) from the node's moments, where that expansion and its two children's agree within
// kTreeTolerance / q of the node's share (its own sum, plus the pixel's first estimate per unit
// solid angle); every other node of at most 2048 texels is summed texel by texel as the brute
// force sums them (the horizon's, the peak's, their cut texels), but where it holds no cut
// texel its leaves wholly above the horizon and a twelfth of the kernel's local width
// (kLeafNarrow) are summed by the same expansion, many leaves at once in float. Adaptive quadrature's error
// estimate (the children's expansion against the parent's) on lightcuts' tree of clustered
// emitters (Walter et al. 2005). Without the 0.25 rad cap, broad lobes' nodes were wide enough
// for both expansions to miss alike (the cosine and Fresnel factors vary there): 1.5e-4 off the
// brute force at roughness 1.
class GgxFullIntegralTree {
 public:
  static constexpr double kTreeTolerance = 5e-5;
  explicit GgxFullIntegralTree(TexelField src);
  const TexelField& field() const { return src_; }
  FullIntegral operator()(glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double alpha, int q = 1) const;

 private:
  TexelField src_;
  DirectionTree tree_;
  // What an expansion reads of a node, compact (the tree's moments are 416 bytes a node): its
  // solid angle's centroid c and its solid angle, and per channel the flux F, sum L (d - c) dw and the six
  // entries of sum L (d - c)(d - c)^T dw (xx, yy, zz, xy, xz, yz); central, so float holds them.
  struct Central {
    float c[3], omega;
    float f[3], m[3][3], q[3][6];
  };
  std::vector<Central> central_;
  std::vector<float> halfAngle_;          // each node's cone half-angle, rad
  // The leaves' Central as arrays (one entry a leaf, in texel order), for expansions many at
  // once: a leaf's centroid, its texels' widest angle from it (rad), its texels, and per
  // channel F, M (3) and Q (6) as Central holds them (index ch * 9 + 0..2 for M, ch * 6 + i for Q).
  struct Leaves {
    std::vector<float> cx, cy, cz, extent, f[3], m[9], q[18];
    std::vector<uint32_t> first, count;
  } leaves_;
  std::vector<uint32_t> firstLeaf_, leafCount_;  // each node's leaves: [firstLeaf, firstLeaf + leafCount) of leaves_
  std::vector<float> x_, y_, z_;          // the texels' directions in tree order, as the brute force reads them
  // An equirect field's m x m grids of a texel (m <= kTableGrid), as TexelField::subdivide makes
  // them, once rather than once a cut texel: per column x and sub-column a, sin and cos of phi at
  // [2 (x m + a)]; per row y and sub-row b, sin and cos of theta and the solid angle at [3 (y m + b)].
  static constexpr int kTableGrid = 8;  // 99% of the cut texels at roughness 0.1 on city (most 2 x 2)
  static_assert(kTableGrid <= TexelField::kGridRadianceMax, "gridRadiance's taps hold the tables' grids");
  std::vector<double> colTrig_[kTableGrid + 1], rowTrig_[kTableGrid + 1];
};

}  // namespace shadelab::glossy
