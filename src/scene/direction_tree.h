// A set of weighted directions (a map's texels: centre direction, radiance times solid angle)
// as a binary tree of cones, each node holding the sums of its texels: flux F = sum L dw, first
// and second moments M = sum L d dw and Q = sum L d d^T dw (per channel), and the same of the
// solid angle. A sum over the texels of L k(d) dw then visits only the nodes where the kernel
// cannot be summed from those moments: exactly where k is linear in d over the node (the clamped
// cosine away from its horizon), or within a stated bound where it is smooth (a lobe, by its
// Taylor remainder). The texels themselves are summed one by one only along a horizon or in a
// lobe's sharp core, so a reference keeps its texel-constant answer at a fraction of the brute
// force's cost (a tree of clustered emitters as in lightcuts: Walter et al. 2005). No GL.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

namespace shadelab {

class DirectionTree {
 public:
  // What a traversal reads at every node, small so that the tree's top stays in cache.
  struct Node {
    float axis[3] = {0, 1, 0};  // unit; the cone about it holds every texel centre of the node
    float cosHalf = -1, sinHalf = 0;  // its half-angle, widened for float rounding; cosHalf < 0: no bound
    uint32_t child = 0;         // 0: a leaf; else its children are child and child + 1
    uint32_t first = 0, count = 0;  // its texels: [first, first + count) of the arrays below
  };
  // What a node adds when it is summed whole (read only then): double, as a sharp lobe's
  // expansion takes differences of nearly equal sums.
  struct Moments {
    glm::dvec3 flux{0.0};         // sum L dw, RGB
    glm::dmat3 moment{0.0};       // column c: sum L_c d dw
    glm::dmat3 second[3] = {glm::dmat3(0.0), glm::dmat3(0.0), glm::dmat3(0.0)};  // channel c: sum L_c d d^T dw
    double omega = 0;             // sum dw
    glm::dvec3 omegaMoment{0.0};  // sum d dw
    glm::dmat3 omegaSecond{0.0};  // sum d d^T dw
  };

  DirectionTree() = default;
  // dirs unit; flux = L dw per texel (>= 0); omega = dw per texel.
  DirectionTree(const std::vector<glm::dvec3>& dirs, const std::vector<glm::vec3>& flux, const std::vector<float>& omega);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Moments>& moments() const { return moments_; }
  size_t size() const { return x.size(); }

  // The texels in tree order (SoA, so a leaf's loop reads streams).
  std::vector<double> x, y, z;  // double: a sharp lobe's c^e needs c to 1e-16 near c = 1
  std::vector<float> r, g, b, w;
  std::vector<uint32_t> source;  // each texel's index in the constructor's arrays

  static constexpr uint32_t kLeafTexels = 32;

 private:
  std::vector<Node> nodes_;
  std::vector<Moments> moments_;
};

// The range [cmin, cmax] of a . d over the node's cone (unit a): [-1, 1] where it has no bound.
inline void coneRange(const DirectionTree::Node& nd, glm::dvec3 a, double& cmin, double& cmax) {
  cmin = -1.0, cmax = 1.0;
  if (nd.cosHalf < 0) return;
  const double c = a.x * nd.axis[0] + a.y * nd.axis[1] + a.z * nd.axis[2], s = std::sqrt(std::max(0.0, 1.0 - c * c));
  if (c < nd.cosHalf) cmax = c * nd.cosHalf + s * nd.sinHalf;   // a outside the cone
  if (c > -nd.cosHalf) cmin = c * nd.cosHalf - s * nd.sinHalf;  // -a outside it
}

// sum_i L_i max(0, n . d_i) dw_i over every texel, exact up to summation order: nodes wholly
// above n's horizon add n . M, nodes wholly below nothing, and only the texels of leaves that the
// horizon crosses are summed one by one.
glm::dvec3 clampedCosineSum(const DirectionTree& t, glm::dvec3 n);

// S = sum_i L_i k(axis . d_i) dw_i and W = sum_i k(axis . d_i) dw_i for a lobe k of c = axis . d
// that is 0 for c <= K::cut and smooth above it. K provides cut, value(c), its derivatives d1(c)
// and d2(c), and maxThird(c0, c1), a bound on |k'''| over [c0, c1] (cut < c0). A node whose range
// of c lies above the cut is summed by k's second-order Taylor expansion about the middle c0 of
// that range, from its moments (sum F (c - c0)^2 = a^T Q a - 2 c0 a.M + c0^2 F), when the
// remainder's bound, |k'''|max (range / 2)^3 / 6 times its flux (its solid angle for W), is
// within absTolS (absTolW) times its solid angle; else its children are visited, and a leaf's
// texels summed one by one. So |S - S_texels| <= absTolS times the solid angle of the nodes
// summed whole (at most the lobe's support), and the same for W.
struct LobeSums {
  glm::dvec3 s{0.0};
  double w = 0;
};
template <class K>
LobeSums lobeSum(const DirectionTree& t, glm::dvec3 axis, const K& k, double absTolS, double absTolW) {
  LobeSums out;
  if (t.nodes().empty()) return out;
  const double cut = k.cut;
  uint32_t stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const uint32_t at = stack[--sp];
    const DirectionTree::Node& nd = t.nodes()[at];
    double cmin, cmax;
    coneRange(nd, axis, cmin, cmax);
    if (cmax <= cut) continue;
    if (cmin > cut) {
      const double c0 = 0.5 * (cmin + cmax), h = 0.5 * (cmax - cmin);
      const DirectionTree::Moments& m = t.moments()[at];
      const double bound = k.maxThird(cmin, cmax) * h * h * h / 6.0;
      if (bound * (m.flux.r + m.flux.g + m.flux.b) <= absTolS * m.omega && bound * m.omega <= absTolW * m.omega) {
        const double k0 = k.value(c0), k1 = k.d1(c0), k2 = 0.5 * k.d2(c0);
        glm::dvec3 first, sq;
        for (int ch = 0; ch < 3; ++ch) {
          const double am = glm::dot(axis, m.moment[ch]);
          first[ch] = am - c0 * m.flux[ch];
          sq[ch] = glm::dot(axis, m.second[ch] * axis) - 2.0 * c0 * am + c0 * c0 * m.flux[ch];
        }
        const double aw = glm::dot(axis, m.omegaMoment);
        const double wSq = glm::dot(axis, m.omegaSecond * axis) - 2.0 * c0 * aw + c0 * c0 * m.omega;
        out.s += k0 * m.flux + k1 * first + k2 * sq;
        out.w += k0 * m.omega + k1 * (aw - c0 * m.omega) + k2 * wSq;
        continue;
      }
    }
    if (nd.child == 0) {
      double sr = 0, sg = 0, sb = 0, sw = 0;
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
        const double c = axis.x * t.x[i] + axis.y * t.y[i] + axis.z * t.z[i];
        if (c <= cut) continue;
        const double v = k.value(c);
        sr += v * t.r[i], sg += v * t.g[i], sb += v * t.b[i], sw += v * t.w[i];
      }
      out.s += glm::dvec3(sr, sg, sb), out.w += sw;
      continue;
    }
    stack[sp++] = nd.child;
    stack[sp++] = nd.child + 1;
  }
  return out;
}

}  // namespace shadelab
