#include "glossy/prefilter.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "core/diff.h"
#include "core/timing.h"
#include "core/error.h"
#include "mapping/equirect.h"
#include "core/conventions.h"

namespace shadelab::glossy {

const char* lobeName(Lobe l) { return l == Lobe::Gauss ? "gauss" : "phong"; }

Lobe parseLobe(const std::string& name) {
  if (name == "gauss") return Lobe::Gauss;
  if (name == "phong") return Lobe::Phong;
  throw Error("unknown lobe '" + name + "' (known: gauss, phong)");
}

double lobeWeight(Lobe l, double c, double e) {
  if (l == Lobe::Phong) return c > 0.0 ? std::pow(c, e) : 0.0;
  const double theta = std::acos(std::clamp(c, -1.0, 1.0));
  return std::exp(-0.5 * e * theta * theta);
}

double lobeCutCos(Lobe l, double e, double rel) {
  if (l == Lobe::Phong) return std::exp(std::log(rel) / e);
  const double theta = std::sqrt(-2.0 * std::log(rel) / e);
  return theta >= conv::kPiD ? -2.0 : std::cos(theta);
}

double levelExponent(const ChainSpec& s, int k) { return s.topExponent * std::pow(4.0, s.levels - 1 - k); }

std::string chainLevelsProblem(int levels, int size) {
  if (levels < kMinChainLevels)
    return std::to_string(levels) + " levels: a glossy chain needs at least " + std::to_string(kMinChainLevels) +
           " (level 0 is the mirror, the lobes start at level 1)";
  // levels > 31 made the shift undefined (x86 wraps it: 34 levels passed for size 256).
  if (levels > 31 || (size >> (levels - 1)) < 1)
    return std::to_string(levels) + " levels do not fit a face of " + std::to_string(size) + " texels (at most log2(size) + 1)";
  return "";
}

void checkSpec(const ChainSpec& s) {
  if (s.size < 2 || (s.size & (s.size - 1)))
    throw Error("glossy chain: the base size " + std::to_string(s.size) + " is not a power of two");
  if (const std::string why = chainLevelsProblem(s.levels, s.size); !why.empty()) throw Error("glossy chain: " + why);
}

int chainLevels(const ParamValues& p) {
  const int levels = p.integer("levels");
  if (p.given("levels")) return levels;
  int fit = 1;
  while (fit < 31 && (p.integer("size") >> fit) >= 1) ++fit;
  return std::min(levels, fit);
}

float lodForExponent(float e, float levelOneExponent, float maxLevel) {
  return std::clamp(1.0f + 0.5f * std::log2(levelOneExponent / e), 0.0f, maxLevel);
}

Source equirectSource(const Image& img) {
  Source s;
  const size_t n = size_t(img.width) * img.height;
  s.dir.resize(n);
  s.radiance.resize(n);
  s.solidAngle.resize(n);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const size_t i = size_t(y) * img.width + x;
      const double u = (x + 0.5) / img.width, v = (y + 0.5) / img.height;
      // equirect.h: u = 0.5 + atan2(x, -z) / 2pi, v = theta / pi from +Y (in double here).
      const double phi = (u - 0.5) * 2.0 * conv::kPiD, theta = v * conv::kPiD;
      s.dir[i] = {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
      s.radiance[i] = glm::dvec3(img.at(x, y));
      s.solidAngle[i] = mapping::equirectTexelSolidAngle(y, img.width, img.height);
    }
  return s;
}

// GL's face table (cubemap.h) in double.
glm::dvec3 faceDir(int face, double sc, double tc) {
  switch (face) {
    case 0: return {1.0, -tc, -sc};
    case 1: return {-1.0, -tc, sc};
    case 2: return {sc, 1.0, tc};
    case 3: return {sc, -1.0, -tc};
    case 4: return {sc, -tc, 1.0};
    default: return {-sc, -tc, -1.0};
  }
}

glm::dvec3 texelDir(int face, int i, int j, int n) {
  return glm::normalize(faceDir(face, 2.0 * (i + 0.5) / n - 1.0, 2.0 * (j + 0.5) / n - 1.0));
}

Source cubeSource(const CubeTexture& c, int level, int onlyFace) {
  Source s;
  for (int f = 0; f < 6; ++f) {
    if (onlyFace >= 0 && f != onlyFace) continue;
    const Image& img = c.faces[f].levels[level];
    for (int j = 0; j < img.height; ++j)
      for (int i = 0; i < img.width; ++i) {
        s.dir.push_back(texelDir(f, i, j, img.width));
        s.radiance.push_back(glm::dvec3(img.at(i, j)));
        s.solidAngle.push_back(mapping::cubeTexelSolidAngle(i, j, img.width));
      }
  }
  return s;
}

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps": the lobe-weighted mean.
glm::dvec3 bruteForce(const Source& src, glm::dvec3 axis, Lobe l, double e) {
  const double cut = lobeCutCos(l, e);
  glm::dvec3 sum(0.0);
  double wsum = 0.0;
  for (size_t i = 0; i < src.dir.size(); ++i) {
    const double c = glm::dot(axis, src.dir[i]);
    if (c <= cut) continue;
    const double w = lobeWeight(l, c, e) * src.solidAngle[i];
    sum += w * src.radiance[i];
    wsum += w;
  }
  return wsum > 0.0 ? sum / wsum : glm::dvec3(0.0);
}

CubeTexture fromLevels(const std::vector<std::vector<Image>>& levels) {
  return fromLevels(std::vector<std::vector<Image>>(levels));
}

CubeTexture fromLevels(std::vector<std::vector<Image>>&& levels) {
  CubeTexture c;
  c.faces.resize(6);
  for (int f = 0; f < 6; ++f) {
    c.faces[f].wrapS = c.faces[f].wrapT = Wrap::ClampToEdge;
    for (std::vector<Image>& l : levels) {
      if (l.size() != 6 || l[f].width != l[0].width || l[f].height != l[f].width)
        throw Error("cube chain: every level needs six square faces of one size");
      c.faces[f].levels.push_back(std::move(l[f]));  // the chain is not held twice
    }
  }
  return c;
}

namespace {

// One coarse level of the source for the fast path: each texel is a 2^m x 2^m block of the base
// face, with its exact solid angle, its radiance summed over that solid angle (energy kept) and the
// luminance centroid of its directions, where the lobe is evaluated. The centroid puts a small
// bright source (a sun) where it is, not at the block's centre, which a plain box mip would do
// (measured on city: 2% rel RMSE at wide levels with box mips).
// Stored a channel an array (the centroid's x, y, z; radiance times solid angle; solid angle), so
// the filter's inner loop reads each as a stream.
struct LevelTable {
  enum Channel { kX, kY, kZ, kR, kG, kB, kOmega, kChannels };
  int n = 0;
  std::vector<float> ch[6][kChannels];
};

// The table of 2^m x 2^m blocks, summed in double straight from the base faces (solid angle,
// radiance, luminance-weighted and plain directions): no full-resolution table of sums is held
// (one in double cost 80 bytes a base texel, 31 MB for a 256^2 cube). omega: the base texel
// solid angles, the same on every face.
LevelTable blockTable(const CubeTexture& box, const std::vector<double>& omega, int m) {
  const int n0 = box.size(), b = 1 << m;
  LevelTable t;
  t.n = n0 >> m;
  const size_t count = size_t(t.n) * t.n;
  for (int f = 0; f < 6; ++f)
    for (std::vector<float>& c : t.ch[f]) c.resize(count);
#pragma omp parallel for collapse(2) schedule(static)
  for (int f = 0; f < 6; ++f)
    for (int bj = 0; bj < t.n; ++bj) {
      const Image& img = box.faces[f].levels[0];
      for (int bi = 0; bi < t.n; ++bi) {
        double w = 0;
        glm::dvec3 l(0.0), centroid(0.0), centre(0.0);  // l: radiance times solid angle
        for (int j = bj * b; j < (bj + 1) * b; ++j)
          for (int i = bi * b; i < (bi + 1) * b; ++i) {
            const double o = omega[size_t(j) * n0 + i];
            const glm::dvec3 L(img.at(i, j)), d = texelDir(f, i, j, n0);
            w += o;
            l += o * L;
            centroid += (o * (0.2126 * L.x + 0.7152 * L.y + 0.0722 * L.z)) * d;
            centre += o * d;
          }
        const size_t k = size_t(bj) * t.n + bi;
        const glm::dvec3 d = glm::normalize(glm::length(centroid) > 1e-30 ? centroid : centre);
        const float v[LevelTable::kChannels] = {float(d.x), float(d.y), float(d.z), float(l.x), float(l.y), float(l.z), float(w)};
        for (int c = 0; c < LevelTable::kChannels; ++c) t.ch[f][c][k] = v[c];
      }
    }
  return t;
}

std::vector<double> baseSolidAngles(int n) {
  std::vector<double> omega(size_t(n) * n);
#pragma omp parallel for
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) omega[size_t(j) * n + i] = mapping::cubeTexelSolidAngle(i, j, n);
  return omega;
}

// Four floats in one SSE register (WebAssembly SIMD where enabled), by the GCC and Clang vector
// extensions: the filter's inner loop runs four blocks at a time without target intrinsics.
typedef float F4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));
inline F4 load4(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline F4 splat(float a) { return F4{a, a, a, a}; }
inline float sum4(F4 v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// Lobe cone half-angle: 4 sigma (weight e^-8 of the peak), within the Phong hemisphere.
double coneAngle(Lobe l, double e) {
  const double theta = 4.0 / std::sqrt(e);
  return std::min(theta, l == Lobe::Phong ? conv::kPiD / 2 : conv::kPiD);
}

// The lobe's weight exp(-e q(x)) against x = 1 - cos(angle to the axis) = |a - d|^2 / 2 (exact in
// float near the peak, unlike 1 - dot): Phong q = -log(1 - x), Gauss q = theta^2 / 2, 0 past the
// cone. Tabulated once per lobe over the cone and interpolated linearly: across the table it falls
// about like e^(-8u), so the step's relative error is under h^2 max|f''/f| / 8 = 5e-7 (h = 1/4096).
struct LobeWeights {
  static constexpr int kSteps = 4096;
  double theta = 0;      // the cone's half-angle
  float scale = 0;       // table steps per unit x (the rim at kSteps)
  std::vector<float> w;  // the weight and its step to the next, at each step; 0 past the rim
  // The weight at x >= 0, without a branch: u is clamped where the table is 0.
  float at(float x) const {
    const float u = std::min(x * scale, float(kSteps + 1));
    const int i = int(u);
    return w[2 * size_t(i)] + (u - float(i)) * w[2 * size_t(i) + 1];
  }
  // The same at four x at once: four table reads, the arithmetic four-wide.
  F4 at(F4 x) const {
    const F4 u0 = x * scale, top = splat(float(kSteps + 1));
    const I4 over = u0 > top;
    const F4 u = F4((over & I4(top)) | (~over & I4(u0)));
    const I4 i = __builtin_convertvector(u, I4);
    const F4 t = u - __builtin_convertvector(i, F4);
    const float *p0 = &w[2 * size_t(i[0])], *p1 = &w[2 * size_t(i[1])], *p2 = &w[2 * size_t(i[2])], *p3 = &w[2 * size_t(i[3])];
    return F4{p0[0], p1[0], p2[0], p3[0]} + t * F4{p0[1], p1[1], p2[1], p3[1]};
  }
};

LobeWeights lobeWeights(Lobe l, double e) {
  LobeWeights t;
  t.theta = coneAngle(l, e);
  const double xCut = 1.0 - std::cos(t.theta);
  t.scale = float(LobeWeights::kSteps / xCut);
  std::vector<float> f(LobeWeights::kSteps + 3, 0.0f);
  for (int i = 0; i <= LobeWeights::kSteps; ++i) {
    const double x = xCut * i / LobeWeights::kSteps;
    const double q = l == Lobe::Phong ? (x < 1.0 ? -std::log1p(-x) : HUGE_VAL) : 0.5 * std::pow(std::acos(std::clamp(1.0 - x, -1.0, 1.0)), 2);
    f[size_t(i)] = float(std::exp(-e * q));
  }
  t.w.assign(2 * f.size(), 0.0f);
  for (size_t i = 0; i + 1 < f.size(); ++i) t.w[2 * i] = f[i], t.w[2 * i + 1] = f[i + 1] - f[i];
  return t;
}

// Face g as a plane: its directions are normalize(n + s u + t v), s, t in [-1, 1] (faceDir).
struct FacePlane {
  glm::dvec3 n, u, v;
};
const std::array<FacePlane, 6>& facePlanes() {
  static const std::array<FacePlane, 6> planes = [] {
    std::array<FacePlane, 6> p{};
    for (int g = 0; g < 6; ++g) {
      const glm::dvec3 n = faceDir(g, 0, 0);
      p[size_t(g)] = {n, faceDir(g, 1, 0) - n, faceDir(g, 0, 1) - n};
    }
    return p;
  }();
  return planes;
}

// Where the line z of a face plane, p = p0 + z w with |p|^2 = z^2 + k and a.p = az z + b, is
// inside the convex cone a.p >= c |p| (c = sqrt(c2) > 0): the roots of
// (az z + b)^2 - c2 (z^2 + k), on the side where a.p >= 0 (squaring adds the opposite cone).
// The cone and the line are convex, so the answer is one interval; false when it is empty.
bool coneChord(double az, double b, double k, double c2, double& lo, double& hi) {
  double alpha = az * az - c2;
  if (std::abs(alpha) < 1e-9) alpha = 1e-9, c2 = az * az - alpha;  // a hair wider: never the linear case
  const double beta = az * b, gamma = b * b - c2 * k, disc = beta * beta - alpha * gamma;
  lo = -HUGE_VAL, hi = HUGE_VAL;
  if (alpha < 0) {  // a bounded chord, or the opposite cone's
    if (disc < 0 || az * (-beta / alpha) + b < 0) return false;
    const double sq = std::sqrt(disc);
    lo = (-beta + sq) / alpha, hi = (-beta - sq) / alpha;
    return true;
  }
  if (disc >= 0) {  // a half-line: the root on the side where a.p grows
    const double sq = std::sqrt(disc);
    if (az > 0) lo = (-beta + sq) / alpha;
    else hi = (-beta - sq) / alpha;
  }
  return true;
}

// The block indices (centres at (2i + 1) / n - 1) inside [lo, hi]; false when none.
bool blockRange(double lo, double hi, int n, int& i0, int& i1) {
  i0 = std::max(0, int(std::ceil((std::max(lo, -2.0) + 1.0) * 0.5 * n - 0.5)));
  i1 = std::min(n - 1, int(std::floor((std::min(hi, 2.0) + 1.0) * 0.5 * n - 0.5)));
  return i0 <= i1;
}

// The rows of a face the cone cos^2 = c2 reaches, as block indices of an n-block face: where a
// row's chord quadratic has real roots, (1 - an^2 - c2) t^2 + 2 an av t + (1 - av^2 - c2) >= 0.
bool coneRows(double an, double av, double c2, int n, int& j0, int& j1) {
  j0 = 0, j1 = n - 1;
  const double A = 1.0 - an * an - c2, B = an * av, C = 1.0 - av * av - c2;
  if (A >= 0) return true;
  const double disc = B * B - A * C;
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  return blockRange((-B + sq) / A, (-B - sq) / A, n, j0, j1);
}

// A table of blocks and where its blocks are read as their four quarters instead: those whose
// centre is within acos(cosIn) of a lane's axis, from `fine` (the table of blocks half as wide).
// cosIn > 1: never.
struct Tier {
  const LevelTable* table = nullptr;
  float cosIn = 2.0f;
};

// GL's face planes in float, for the blocks' centres.
struct FacePlaneF {
  glm::vec3 n, u, v;
};
const std::array<FacePlaneF, 6>& facePlanesF() {
  static const std::array<FacePlaneF, 6> planes = [] {
    std::array<FacePlaneF, 6> p{};
    for (int g = 0; g < 6; ++g) p[size_t(g)] = {glm::vec3(facePlanes()[size_t(g)].n), glm::vec3(facePlanes()[size_t(g)].u), glm::vec3(facePlanes()[size_t(g)].v)};
    return p;
  }();
  return planes;
}

inline bool anyLane(I4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps": the kernel-weighted
// mean of the blocks, for a tile of four axes at once (four neighbouring texels, one a lane): each
// block's centroid, radiance and solid angle are read once for the four, and every operation is
// four lanes wide. The kernel W is radial in x = 1 - cos(angle to the axis) = |a - d|^2 / 2 (exact
// in float near the peak, unlike 1 - dot), evaluated at the block's luminance centroid; it is 0
// past its cone (W::theta), so reading blocks outside a lane's own cone changes nothing. The
// blocks read are those of the coarsest tier whose centre is inside the union of the lanes' cones
// widened by a block's half-diagonal (which bounds the angle to any point of the block: projecting
// a face plane onto the sphere shrinks distances), row by row from the cone's chord of each row,
// so no block of a cone is missed. A block of a tier T > 0 near a lane's axis (Tier::cosIn) is
// read for that lane as its four quarters from tier T - 1, recursively: fine blocks where the
// kernel is high and steep, coarse ones on its tail, a partition of the sphere for every lane.
// Running sums of the four lanes: radiance times weight, and weight times solid angle.
struct Acc4 {
  F4 r = splat(0.0f), g = splat(0.0f), b = splat(0.0f), w = splat(0.0f);
};

template <class W>
struct TileFilter {
  const Tier* tiers;
  const W& w;
  F4 ax, ay, az;

  // Block k of table t for the lanes in `use`.
  __attribute__((always_inline)) void add(const LevelTable& t, int g, size_t k, I4 use, Acc4& acc) const {
    const auto* c = t.ch[g];
    const F4 ex = ax - c[LevelTable::kX][k], ey = ay - c[LevelTable::kY][k], ez = az - c[LevelTable::kZ][k];
    const F4 wt = F4(I4(w.at(0.5f * (ex * ex + ey * ey + ez * ez))) & use);
    acc.r += wt * c[LevelTable::kR][k], acc.g += wt * c[LevelTable::kG][k], acc.b += wt * c[LevelTable::kB][k];
    acc.w += wt * c[LevelTable::kOmega][k];
  }
  // The lanes of `mask` for which block (i, j) of tier T > 0 is near the axis: its centre p on the
  // face plane within acos(cosIn), a.p >= cosIn |p|, squared (no root).
  __attribute__((always_inline)) I4 inner(int T, int g, int i, int j, I4 mask) const {
    const float cosIn = tiers[T].cosIn;
    if (cosIn > 1.0f) return I4{0, 0, 0, 0};
    const int n = tiers[T].table->n;
    const FacePlaneF& f = facePlanesF()[size_t(g)];
    const float s = (2.0f * i + 1.0f) / n - 1.0f, tc = (2.0f * j + 1.0f) / n - 1.0f;
    const glm::vec3 p = f.n + s * f.u + tc * f.v;
    const F4 d = ax * p.x + ay * p.y + az * p.z;
    return mask & I4(d > 0.0f) & I4(d * d >= cosIn * cosIn * (1.0f + s * s + tc * tc));
  }
  // Block (i, j) of tier T for the lanes in `mask`: whole where it is far from a lane's axis,
  // else as its four blocks of tier T - 1.
  __attribute__((always_inline)) void visit(int T, int g, int i, int j, I4 mask, Acc4& acc) const {
    const LevelTable& t = *tiers[T].table;
    I4 use = mask;
    if (T > 0) {
      const I4 in = inner(T, g, i, j, mask);
      if (anyLane(in)) {
        use = mask & ~in;
        if (T == 1) {  // the common case, in registers
          const LevelTable& f = *tiers[0].table;
          Acc4 q;
          for (int b = 0; b < 2; ++b) {
            const size_t k = size_t(2 * j + b) * f.n + 2 * i;
            add(f, g, k, in, q), add(f, g, k + 1, in, q);
          }
          acc.r += q.r, acc.g += q.g, acc.b += q.b, acc.w += q.w;
        } else {
          for (int q = 0; q < 4; ++q) deeper(T - 1, g, 2 * i + (q & 1), 2 * j + (q >> 1), in, acc);
        }
      }
    }
    add(t, g, size_t(j) * t.n + i, use, acc);
  }
  __attribute__((noinline)) void deeper(int T, int g, int i, int j, I4 mask, Acc4& acc) const { visit(T, g, i, j, mask, acc); }
};

// The four lanes' means: tiers[0 .. top], top the coarsest; seamFix false reads face ownFace alone.
template <class W>
void filterTile(const Tier* tiers, int top, const W& w, const glm::dvec3 (&axis)[4], int ownFace, bool seamFix, glm::dvec3 (&out)[4]) {
  const glm::dvec3 centre = glm::normalize(axis[0] + axis[1] + axis[2] + axis[3]);
  double spread = 0.0;
  for (const glm::dvec3& a : axis) spread = std::max(spread, std::acos(std::clamp(glm::dot(a, centre), -1.0, 1.0)));
  const int n = tiers[top].table->n;
  const double wide = w.theta + 1.4143 / n + spread + 1e-6;
  const bool everywhere = wide >= 0.5 * conv::kPiD;
  const double c2 = everywhere ? 0.0 : std::pow(std::cos(wide), 2);
  const TileFilter<W> tf{tiers, w, F4{float(axis[0].x), float(axis[1].x), float(axis[2].x), float(axis[3].x)},
                         F4{float(axis[0].y), float(axis[1].y), float(axis[2].y), float(axis[3].y)},
                         F4{float(axis[0].z), float(axis[1].z), float(axis[2].z), float(axis[3].z)}};
  double l[4][4] = {};  // per lane: r, g, b, w, summed a row at a time in double
  const I4 all = I4{-1, -1, -1, -1};
  for (int g = 0; g < 6; ++g) {
    if (!seamFix && g != ownFace) continue;
    const FacePlane& f = facePlanes()[size_t(g)];
    const double an = glm::dot(centre, f.n), au = glm::dot(centre, f.u), av = glm::dot(centre, f.v);
    int j0 = 0, j1 = n - 1;
    if (!everywhere && !coneRows(an, av, c2, n, j0, j1)) continue;
    for (int j = j0; j <= j1; ++j) {
      const double tc = 2.0 * (j + 0.5) / n - 1.0;
      int i0 = 0, i1 = n - 1;
      double lo, hi;
      if (!everywhere && (!coneChord(au, an + tc * av, 1.0 + tc * tc, c2, lo, hi) || !blockRange(lo, hi, n, i0, i1))) continue;
      Acc4 acc;
      for (int i = i0; i <= i1; ++i) tf.visit(top, g, i, j, all, acc);
      for (int q = 0; q < 4; ++q) l[q][0] += acc.r[q], l[q][1] += acc.g[q], l[q][2] += acc.b[q], l[q][3] += acc.w[q];
    }
  }
  for (int q = 0; q < 4; ++q) out[q] = l[q][3] > 0.0 ? glm::dvec3(l[q][0], l[q][1], l[q][2]) / l[q][3] : glm::dvec3(0.0);
}

// Every texel of six n x n faces by tiles of 2 x 2 texels (a face's last row and column, where n
// is odd, as tiles whose spare lanes repeat a texel).
template <class W>
std::vector<Image> filterFaces(const Tier* tiers, int top, const W& w, int n, bool seamFix) {
  std::vector<Image> faces(6, Image(n, n));
  const int tiles = (n + 1) / 2;
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int f = 0; f < 6; ++f)
    for (int tj = 0; tj < tiles; ++tj)
      for (int ti = 0; ti < tiles; ++ti) {
        glm::dvec3 axis[4], out[4];
        for (int q = 0; q < 4; ++q) axis[q] = texelDir(f, std::min(2 * ti + (q & 1), n - 1), std::min(2 * tj + (q >> 1), n - 1), n);
        filterTile(tiers, top, w, axis, f, seamFix, out);
        for (int q = 0; q < 4; ++q) {
          const int i = 2 * ti + (q & 1), j = 2 * tj + (q >> 1);
          if (i < n && j < n) faces[f].at(i, j) = glm::vec3(out[q]);
        }
      }
  return faces;
}

}  // namespace

namespace {
// The block table level k filters from: blocks of the base (2/n wide at a face centre) no wider
// than sigma_k / rho. Blocks per sigma: 1 at level 1 (the costly level; 0.4% rel RMSE on city),
// 2 at level 2, 4 beyond (cheap there, and wide lobes over few blocks err most: 0.9% with 2).
// Levels go in order and their block size never shrinks, so one table is held at a time.
struct Tables {
  explicit Tables(const CubeTexture& b) : box(b), omega(baseSolidAngles(b.size())) {}
  const CubeTexture& box;
  std::vector<double> omega;
  LevelTable current;
  int m = -1;
};

// The table of blocks no wider than sigma / rho (base texels are 2/size wide at a face centre),
// of 2^m texels that tile the face (a side that is not a power of two takes smaller blocks).
const LevelTable& tableForSigma(Tables& tables, double sigma, double rho) {
  const int size = tables.box.size();
  int m = std::max(0, int(std::floor(std::log2(size * sigma / (2.0 * rho)) + 1e-9)));
  while (m > 0 && size % (1 << m) != 0) --m;
  if (m != tables.m) {
    tables.current = LevelTable();  // freed before the next is made
    tables.current = blockTable(tables.box, tables.omega, m);
    tables.m = m;
  }
  return tables.current;
}

const LevelTable& tableFor(Tables& tables, const ChainSpec& s, int k, double rho = 0) {
  return tableForSigma(tables, 1.0 / std::sqrt(levelExponent(s, k)), rho > 0 ? rho : defaultBlocksPerSigma(k));
}
}  // namespace

namespace {
// Level k's six faces from table t.
std::vector<Image> filterLevel(const LevelTable& t, const ChainSpec& s, int k) {
  const Tier tier{&t};
  return filterFaces(&tier, 0, lobeWeights(s.lobe, levelExponent(s, k)), s.size >> k, s.seamFix);
}
}  // namespace

struct LobeSource::Cache {
  explicit Cache(int size) : omega(baseSolidAngles(size)) {}
  std::vector<double> omega;
  std::map<int, LevelTable> tables;
};

LobeSource::LobeSource(const CubeTexture& box) : box_(box), cache_(std::make_unique<Cache>(box.size())) {}
LobeSource::~LobeSource() = default;

namespace {
// The table of 2^m x 2^m blocks of src, made the first time it is asked for.
const LevelTable& cachedTable(const LobeSource& src, int m) {
  auto& tables = src.cache().tables;
  auto it = tables.find(m);
  if (it == tables.end()) it = tables.emplace(m, blockTable(src.box(), src.cache().omega, m)).first;
  return it->second;
}

// One lobe's filter from `src`: blocks of blocksPerSigma per sigma (tableForSigma's rule), and
// with innerSigmas > 0 those only within innerSigmas sigma of the axis and blocks twice as wide beyond.
struct LobeFilter {
  LobeFilter(const LobeSource& src, Lobe lobe, double e, double blocksPerSigma, double innerSigmas) : lw(lobeWeights(lobe, e)) {
    const int size = src.box().size();
    int m = std::max(0, int(std::floor(std::log2(size * (1.0 / std::sqrt(e)) / (2.0 * blocksPerSigma)) + 1e-9)));
    while (m > 0 && size % (1 << m) != 0) --m;
    const double inner = innerSigmas / std::sqrt(e);
    bool split = innerSigmas > 0 && m + 1 <= int(std::log2(double(size))) && size % (2 << m) == 0;
    // Where the cone covers the sphere or the inner one passes the hemisphere, all from one table.
    split = split && lw.theta + 1.4143 / (size >> (m + 1)) < 0.5 * conv::kPiD && inner < 0.5 * conv::kPiD;
    tiers[0].table = &cachedTable(src, m);
    if (split) tiers[1] = {&cachedTable(src, m + 1), float(std::cos(inner))}, top = 1;
  }
  Tier tiers[2];
  int top = 0;
  LobeWeights lw;
};
}  // namespace

std::vector<Image> prefilterLobe(const CubeTexture& box, Lobe lobe, double e, int n, bool seamFix, double blocksPerSigma,
                                 double innerSigmas) {
  return prefilterLobe(LobeSource(box), lobe, e, n, seamFix, blocksPerSigma, innerSigmas);
}

std::vector<Image> prefilterLobe(const LobeSource& src, Lobe lobe, double e, int n, bool seamFix, double blocksPerSigma,
                                 double innerSigmas) {
  if (n < 1 || n > src.box().size()) throw Error("glossy chain: a lobe's face side must be 1 to the source's");
  const LobeFilter filter(src, lobe, e, blocksPerSigma, innerSigmas);
  return filterFaces(filter.tiers, filter.top, filter.lw, n, seamFix);
}

Image prefilterLobeMap(const CubeTexture& box, Lobe lobe, double e, const mapping::MapSpec& map, int w, int h,
                       double blocksPerSigma, double innerSigmas) {
  return prefilterLobeMap(LobeSource(box), lobe, e, map, w, h, blocksPerSigma, innerSigmas);
}

Image prefilterLobeMap(const LobeSource& src, Lobe lobe, double e, const mapping::MapSpec& map, int w, int h,
                       double blocksPerSigma, double innerSigmas) {
  if (w < 1 || h < 1) throw Error("glossy chain: a lobe's map must be at least 1 x 1");
  const LobeFilter filter(src, lobe, e, blocksPerSigma, innerSigmas);
  Image img(w, h);
  const int tw = (w + 1) / 2, th = (h + 1) / 2;
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      glm::dvec3 axis[4], out[4];
      for (int q = 0; q < 4; ++q) {
        const int x = std::min(2 * tx + (q & 1), w - 1), y = std::min(2 * ty + (q >> 1), h - 1);
        glm::vec3 d;
        map.uvToDir({(x + 0.5f) / w, (y + 0.5f) / h}, d);  // outside a map's valid area: the nearest direction
        axis[q] = glm::normalize(glm::dvec3(d));
      }
      filterTile(filter.tiers, filter.top, filter.lw, axis, 0, true, out);
      for (int q = 0; q < 4; ++q) {
        const int x = 2 * tx + (q & 1), y = 2 * ty + (q >> 1);
        if (x < w && y < h) img.at(x, y) = glm::vec3(out[q]);
      }
    }
  return img;
}

double defaultBlocksPerSigma(int k) { return k == 1 ? 1.0 : k == 2 ? 2.0 : 4.0; }

namespace {
// The GGX split sum's kernel at n = v = r (split_sum.h): D(h) (r.l)+ with (r.h)^2 = (1 + r.l) / 2,
// so D is proportional to 1 / (a^2 + (1 - a^2) x / 2)^2 at x = 1 - r.l: radial about r, 0 past
// its hemisphere, evaluated as it stands (no table: its peak is a^-4 and its tail falls as x^-2).
struct GgxWeights {
  double theta = 0.5 * conv::kPiD;
  float a2 = 1, b = 0;
  F4 at(F4 x) const {
    const F4 t = a2 + b * x, c = 1.0f - x;
    return F4(I4(c / (t * t)) & I4(c > 0.0f));
  }
};
}  // namespace

std::vector<Image> prefilterGgxLobe(const CubeTexture& box, double alpha, int n, const GgxBlocks& b) {
  const int size = box.size();
  if (n < 1 || n > size) throw Error("GGX chain: a level's face side must be 1 to the source's");
  if (!(alpha > 0) || !(b.perAlpha > 0) || !(b.ring > 0)) throw Error("GGX chain: alpha and the block settings must be > 0");
  // The finest blocks no wider than alpha / perAlpha (2 / n0 at a face centre: its peak's width
  // is about alpha), and no coarser than faces of kTopBlocks; each tier above has blocks twice as
  // wide, read beyond b.ring of its block widths of the axis (the tail's relative slope there is
  // 4 / theta, so a block spans 4 / ring of it). The coarsest tier is the last whose ring is
  // inside the hemisphere.
  int m = std::max(0, int(std::floor(std::log2(size * alpha / (2.0 * b.perAlpha)) + 1e-9)));
  while (m > 0 && (size >> m) < kGgxTopBlocks) --m;
  std::vector<LevelTable> tables;
  std::vector<Tier> tiers;
  const std::vector<double> omega = baseSolidAngles(size);
  tables.reserve(32);
  for (int t = m; (size >> t) >= 1; ++t) {
    const double ring = b.ring * 2.0 / (size >> t);
    if (t > m && (ring >= 0.5 * conv::kPiD || (size >> t) < kGgxTopBlocks)) break;
    tables.push_back(blockTable(box, omega, t));
    tiers.push_back({nullptr, t > m ? float(std::cos(ring)) : 2.0f});
  }
  for (size_t t = 0; t < tiers.size(); ++t) tiers[t].table = &tables[t];
  GgxWeights w;
  w.a2 = float(alpha * alpha), w.b = float(0.5 * (1.0 - alpha * alpha));
  return filterFaces(tiers.data(), int(tiers.size()) - 1, w, n, true);
}

CubeTexture prefilterFast(const CubeTexture& box, const ChainSpec& s) {
  checkSpec(s);
  if (box.size() != s.size) throw Error("glossy chain: the source cube is not of the chain's base size");
  std::vector<std::vector<Image>> levels(s.levels);
  for (int f = 0; f < 6; ++f) levels[0].push_back(box.faces[f].levels[0]);
  Tables tables(box);
  for (int k = 1; k < s.levels; ++k) levels[k] = filterLevel(tableFor(tables, s, k), s, k);
  return fromLevels(std::move(levels));
}

std::string levelChoiceTable(const TunedChain& t, double maxError) {
  std::string out;
  char b[256];
  std::snprintf(b, sizeof b, "--max-error %g: per level, each fast-path setting (blocks per lobe sigma) timed (CPU s) and measured "
                "against brute force on the same texels; * = the cheapest that meets it, d = the default\n", maxError);
  out += b;
  for (const LevelChoice& c : t.levels) {
    std::snprintf(b, sizeof b, "level %d (exponent %.4g, %d texels, brute force %.3f ms/texel):", c.level, c.exponent, c.samples,
                  1e3 * c.bruteSecondsPerTexel);
    out += b;
    for (size_t i = 0; i < c.seconds.size(); ++i) {
      const bool isDefault = c.blocksPerSigma[i] == defaultBlocksPerSigma(c.level);
      std::snprintf(b, sizeof b, "  %s%s%g/sigma %.3f s %.5f", int(i) == c.chosen ? "*" : " ", isDefault ? "d" : " ",
                    c.blocksPerSigma[i], c.seconds[i], c.relRmse[i]);
      out += b;
    }
    out += c.met ? "\n" : "  (none meets it: the most accurate is used)\n";
  }
  return out;
}

TunedChain prefilterToError(const CubeTexture& box, const Source& src, const ChainSpec& s, double maxError,
                            int samples, unsigned seed) {
  checkSpec(s);
  if (box.size() != s.size) throw Error("glossy chain: the source cube is not of the chain's base size");
  if (!(maxError > 0)) throw Error("--max-error must be > 0");
  TunedChain out;
  std::vector<std::vector<Image>> levels(s.levels);
  for (int f = 0; f < 6; ++f) levels[0].push_back(box.faces[f].levels[0]);
  std::mt19937 rng(seed);
  for (int k = 1; k < s.levels; ++k) {
    const int n = s.size >> k;
    const double e = levelExponent(s, k);
    // The same texels for every candidate; brute force once.
    std::vector<std::array<int, 3>> texels;
    if (6 * n * n <= samples) {
      for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) texels.push_back({f, i, j});
    } else {
      std::uniform_int_distribution<int> face(0, 5), t(0, n - 1);
      for (int q = 0; q < samples; ++q) {
        const int f = face(rng), i = t(rng), j = t(rng);
        texels.push_back({f, i, j});
      }
    }
    std::vector<glm::dvec3> want(texels.size());
    const auto b0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 4)
    for (size_t q = 0; q < texels.size(); ++q)
      want[q] = bruteForce(src, texelDir(texels[q][0], texels[q][1], texels[q][2], n), s.lobe, e);
    LevelChoice c;
    c.level = k;
    c.exponent = e;
    c.bruteSecondsPerTexel = std::chrono::duration<double>(std::chrono::steady_clock::now() - b0).count() / texels.size();
    std::vector<std::vector<Image>> candidates;
    for (double rho : kBlocksPerSigmaChoices) {
      Tables tables(box);
      // Process CPU time: what the setting costs, not how long a shared machine made it wait.
      const double t0 = processCpuMs();
      std::vector<Image> faces = filterLevel(tableFor(tables, s, k, rho), s, k);
      const double seconds = (processCpuMs() - t0) * 1e-3;
      double se = 0, sr = 0;
      for (size_t q = 0; q < texels.size(); ++q) {
        const glm::dvec3 d = glm::dvec3(faces[texels[q][0]].at(texels[q][1], texels[q][2])) - want[q];
        se += glm::dot(d, d), sr += glm::dot(want[q], want[q]);
      }
      c.blocksPerSigma.push_back(rho), c.seconds.push_back(seconds), c.relRmse.push_back(std::sqrt(se) / std::max(std::sqrt(sr), 1e-30));  // as core/diff.h: a black map is 0, not 0/0
      candidates.push_back(std::move(faces));
    }
    // The cheapest that meets the budget; where none does, the most accurate.
    int best = -1;
    for (size_t i = 0; i < c.seconds.size(); ++i)
      if (c.relRmse[i] <= maxError && (best < 0 || c.seconds[i] < c.seconds[best])) best = int(i);
    c.met = best >= 0;
    if (best < 0)
      best = int(std::min_element(c.relRmse.begin(), c.relRmse.end()) - c.relRmse.begin());
    c.chosen = best;
    c.samples = int(texels.size());
    levels[k] = std::move(candidates[best]);
    out.levels.push_back(c);
  }
  out.chain = fromLevels(std::move(levels));
  return out;
}

Texture2D prefilterMap(const CubeTexture& box, const ChainSpec& s, const mapping::MapSpec& map, Image level0) {
  checkSpec(s);
  if (box.size() != s.size) throw Error("glossy chain: the source cube is not of the chain's base size");
  Texture2D out;
  out.wrapS = map.wrapS;
  out.wrapT = map.wrapT;
  out.levels.push_back(std::move(level0));
  for (int k = 1; k < s.levels; ++k)
    out.levels.push_back(prefilterLobeMap(box, s.lobe, levelExponent(s, k), map, map.aspectW * (s.size >> k),
                                          map.aspectH * (s.size >> k), defaultBlocksPerSigma(k)));
  return out;
}

CubeTexture prefilterBrute(const CubeTexture& box, const Source& src, const ChainSpec& s) {
  checkSpec(s);
  std::vector<std::vector<Image>> levels(s.levels);
  for (int f = 0; f < 6; ++f) levels[0].push_back(box.faces[f].levels[0]);
  for (int k = 1; k < s.levels; ++k) {
    const int n = s.size >> k;
    levels[k].assign(6, Image(n, n));
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          levels[k][f].at(i, j) = glm::vec3(bruteForce(src, texelDir(f, i, j, n), s.lobe, levelExponent(s, k)));
  }
  return fromLevels(std::move(levels));
}

namespace {
struct Sampled {
  std::vector<glm::dvec3> got, want;
  double seconds;
};
Sampled sampleLevel(const CubeTexture& chain, const Source& src, const ChainSpec& s, int k, int samples,
                    std::mt19937& rng, bool edgesOnly) {
  const int n = s.size >> k;
  std::vector<std::array<int, 3>> texels;
  auto onEdge = [n](int i, int j) { return i == 0 || j == 0 || i == n - 1 || j == n - 1; };
  if (6 * n * n <= samples) {
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          if (!edgesOnly || onEdge(i, j)) texels.push_back({f, i, j});
  } else {
    std::uniform_int_distribution<int> face(0, 5), t(0, n - 1), side(0, 3);
    for (int q = 0; q < samples; ++q) {
      int i = t(rng), j = t(rng);
      if (edgesOnly) {  // move the texel onto one of the four borders
        const int b = side(rng);
        (b < 2 ? i : j) = (b % 2) ? n - 1 : 0;
      }
      texels.push_back({face(rng), i, j});
    }
  }
  Sampled out{std::vector<glm::dvec3>(texels.size()), std::vector<glm::dvec3>(texels.size()), 0.0};
  const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 4)
  for (size_t q = 0; q < texels.size(); ++q) {
    const auto [f, i, j] = texels[q];
    out.got[q] = glm::dvec3(chain.faces[f].levels[k].at(i, j));
    out.want[q] = bruteForce(src, texelDir(f, i, j, n), s.lobe, levelExponent(s, k));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}
}  // namespace

std::vector<LevelError> compareWithBrute(const CubeTexture& chain, const Source& src, const ChainSpec& s,
                                         int samples, unsigned seed, bool edgesOnly) {
  std::mt19937 rng(seed);
  std::vector<LevelError> out;
  for (int k = 1; k < s.levels; ++k) {
    const Sampled m = sampleLevel(chain, src, s, k, samples, rng, edgesOnly);
    const DiffStats d = diffValues(m.got, m.want);  // the lab's one error module
    out.push_back({k, levelExponent(s, k), d.relRmse, d.maxRel, d.p99Rel, int(m.got.size()), m.seconds / m.got.size()});
  }
  return out;
}

double pooledRelRmse(const CubeTexture& chain, const Source& src, const ChainSpec& s, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<glm::dvec3> got, want;
  for (int k = 1; k < s.levels; ++k) {
    const Sampled m = sampleLevel(chain, src, s, k, samples, rng, false);
    got.insert(got.end(), m.got.begin(), m.got.end());
    want.insert(want.end(), m.want.begin(), m.want.end());
  }
  return diffValues(got, want).relRmse;
}

}  // namespace shadelab::glossy
