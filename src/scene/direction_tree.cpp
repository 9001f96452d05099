#include "scene/direction_tree.h"

#include <algorithm>

namespace shadelab {

namespace {

// A texel as the build moves it: its direction, its index in the constructor's arrays, its flux
// and solid angle. The build permutes these in place (each node's texels contiguous), so its
// passes over a node, and a leaf's moments, read memory in order rather than through an index.
struct Point {
  double x, y, z;
  uint32_t source;
  float r, g, b, w;
  double operator[](int a) const { return a == 0 ? x : (a == 1 ? y : z); }
};

struct Builder {
  std::vector<Point>& points;
  std::vector<DirectionTree::Node>& nodes;
  std::vector<DirectionTree::Moments>& moments;

  // How many nodes a node of count texels has below it: the split depends on count alone, so
  // every subtree's place in the arrays is known before it is built, and the two halves are
  // built at once (depth first, children in pairs: the layout a serial build gives).
  static uint32_t below(uint32_t count) {
    if (count <= DirectionTree::kLeafTexels) return 0;
    return 2 + below(count / 2) + below(count - count / 2);
  }

  // Fills nodes[at] with the texels points[first, first + count), its descendants from
  // nodes[base] on (its children at base and base + 1).
  void build(uint32_t at, uint32_t first, uint32_t count, uint32_t base) {
    DirectionTree::Node nd;
    nd.first = first, nd.count = count;
    const Point* p = points.data() + first;
    glm::dvec3 sum(0.0), lo(2.0), hi(-2.0);
    for (uint32_t i = 0; i < count; ++i) {
      const glm::dvec3 d(p[i].x, p[i].y, p[i].z);
      sum += d, lo = glm::min(lo, d), hi = glm::max(hi, d);
    }
    const double len = glm::length(sum);
    if (len > 1e-9 * count) {
      const glm::vec3 axis = glm::normalize(glm::vec3(sum / len));
      nd.axis[0] = axis.x, nd.axis[1] = axis.y, nd.axis[2] = axis.z;
      const double ax = axis.x, ay = axis.y, az = axis.z;
      double cosMin = 1.0;
      for (uint32_t i = 0; i < count; ++i) cosMin = std::min(cosMin, ax * p[i].x + ay * p[i].y + az * p[i].z);
      // Widened by the float axis' rounding in a traversal's dot product, so every centre is inside.
      cosMin -= 1e-6;
      if (cosMin >= 0.0) nd.cosHalf = float(cosMin), nd.sinHalf = float(std::min(1.0, std::sqrt(std::max(0.0, 1.0 - cosMin * cosMin)) + 1e-6));
    }
    if (count > DirectionTree::kLeafTexels) {
      // Split at the median along the box's widest axis.
      const glm::dvec3 ext = hi - lo;
      const int ax = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
      const uint32_t half = count / 2;
      std::nth_element(points.begin() + first, points.begin() + first + half, points.begin() + first + count,
                       [ax](const Point& a, const Point& b) { return a[ax] < b[ax]; });
      nd.child = base;
      nodes[at] = nd;
      const uint32_t rightBase = base + 2 + below(half);
      // Halves of over kTaskTexels texels become tasks (the caller's parallel region's threads).
      constexpr uint32_t kTaskTexels = 1u << 15;
#pragma omp task default(shared) if (count > kTaskTexels)
      build(nd.child, first, half, base + 2);
      build(nd.child + 1, first + half, count - half, rightBase);
#pragma omp taskwait
      // A node's moments are its children's summed (each texel's products taken once, in its leaf).
      DirectionTree::Moments& m = moments[at];
      const DirectionTree::Moments &a = moments[nd.child], &b = moments[nd.child + 1];
      m.flux = a.flux + b.flux, m.moment = a.moment + b.moment, m.omega = a.omega + b.omega;
      for (int c = 0; c < 3; ++c) m.second[c] = a.second[c] + b.second[c];
      m.omegaMoment = a.omegaMoment + b.omegaMoment, m.omegaSecond = a.omegaSecond + b.omegaSecond;
      return;
    }
    nodes[at] = nd;
    DirectionTree::Moments& m = moments[at];
    for (uint32_t i = 0; i < count; ++i) {
      const glm::dvec3 d(p[i].x, p[i].y, p[i].z), f(p[i].r, p[i].g, p[i].b);
      const double w = p[i].w;
      m.flux += f;
      const glm::dmat3 dd = glm::outerProduct(d, d);
      for (int c = 0; c < 3; ++c) m.moment[c] += f[c] * d, m.second[c] += f[c] * dd;
      m.omega += w;
      m.omegaMoment += w * d;
      m.omegaSecond += w * dd;
    }
  }
};

}  // namespace

DirectionTree::DirectionTree(const std::vector<glm::dvec3>& dirs, const std::vector<glm::vec3>& flux, const std::vector<float>& omega) {
  const uint32_t n = uint32_t(dirs.size());
  if (n == 0) return;
  std::vector<Point> points(n);
#pragma omp parallel for schedule(static)
  for (uint32_t i = 0; i < n; ++i) points[i] = {dirs[i].x, dirs[i].y, dirs[i].z, i, flux[i].r, flux[i].g, flux[i].b, omega[i]};
  Builder bld{points, nodes_, moments_};
  nodes_.resize(size_t(1) + Builder::below(n));
  moments_.resize(nodes_.size());
#pragma omp parallel
#pragma omp single
  bld.build(0, 0, n, 1);
  // In parallel, each array resized (its fresh pages zeroed) by one thread and then filled by
  // all: done serially, this took as long as the build itself at 2^19 texels.
#pragma omp parallel for schedule(dynamic, 1)
  for (int a = 0; a < 8; ++a) {
    if (a < 3) (a == 0 ? x : (a == 1 ? y : z)).resize(n);
    else if (a < 7) (a == 3 ? r : (a == 4 ? g : (a == 5 ? b : w))).resize(n);
    else source.resize(n);
  }
#pragma omp parallel for schedule(static)
  for (uint32_t i = 0; i < n; ++i) {
    const Point& p = points[i];
    x[i] = p.x, y[i] = p.y, z[i] = p.z, source[i] = p.source;
    r[i] = p.r, g[i] = p.g, b[i] = p.b, w[i] = p.w;
  }
}

glm::dvec3 clampedCosineSum(const DirectionTree& t, glm::dvec3 n) {
  glm::dvec3 e(0.0);
  if (t.nodes().empty()) return e;
  uint32_t stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const uint32_t at = stack[--sp];
    const DirectionTree::Node& nd = t.nodes()[at];
    double cmin, cmax;
    coneRange(nd, n, cmin, cmax);
    if (cmin >= 0.0) {  // every centre above the horizon: linear
      e += n * t.moments()[at].moment;
      continue;
    }
    if (cmax <= 0.0) continue;  // every centre below
    if (nd.child == 0) {
      double sr = 0, sg = 0, sb = 0;
      for (uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
        const double c = std::max(n.x * t.x[i] + n.y * t.y[i] + n.z * t.z[i], 0.0);
        sr += c * t.r[i], sg += c * t.g[i], sb += c * t.b[i];
      }
      e += glm::dvec3(sr, sg, sb);
      continue;
    }
    stack[sp++] = nd.child;
    stack[sp++] = nd.child + 1;
  }
  return e;
}

}  // namespace shadelab
