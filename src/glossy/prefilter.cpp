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

// Adds row j of face g's blocks i0..i1 (table t) weighted by the lobe about a.
struct Sums {
  glm::dvec3 l{0.0};
  double w = 0.0;
};
void addRow(const LevelTable& t, int g, int j, int i0, int i1, glm::vec3 a, const LobeWeights& lw, Sums& out) {
  const size_t row = size_t(j) * t.n;
  const auto* c = t.ch[g];
  const float *dx = c[LevelTable::kX].data() + row, *dy = c[LevelTable::kY].data() + row, *dz = c[LevelTable::kZ].data() + row;
  const float *lr = c[LevelTable::kR].data() + row, *lg = c[LevelTable::kG].data() + row, *lb = c[LevelTable::kB].data() + row;
  const float* omega = c[LevelTable::kOmega].data() + row;
  F4 vr = splat(0.0f), vg = vr, vb = vr, vw = vr;
  int i = i0;
  for (; i + 3 <= i1; i += 4) {
    const F4 ex = a.x - load4(dx + i), ey = a.y - load4(dy + i), ez = a.z - load4(dz + i);
    const F4 w = lw.at(0.5f * (ex * ex + ey * ey + ez * ez));
    vr += w * load4(lr + i), vg += w * load4(lg + i), vb += w * load4(lb + i), vw += w * load4(omega + i);
  }
  float sr = sum4(vr), sg = sum4(vg), sb = sum4(vb), sw = sum4(vw);
  for (; i <= i1; ++i) {
    const float ex = a.x - dx[i], ey = a.y - dy[i], ez = a.z - dz[i];
    const float w = lw.at(0.5f * (ex * ex + ey * ey + ez * ez));
    sr += w * lr[i], sg += w * lg[i], sb += w * lb[i], sw += w * omega[i];
  }
  out.l += glm::dvec3(sr, sg, sb);
  out.w += sw;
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

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps": the lobe-weighted mean of
// the blocks whose luminance centroid is inside the lobe's cone. The blocks visited are those
// whose centre is inside the cone widened by a block's half-diagonal (which bounds the angle to
// any point of the block: projecting a face plane onto the sphere shrinks distances), row by row
// from the cone's chord of each row, so no block of the cone is missed and few outside are read.
// With `fine` (the table of blocks half as wide, t's blocks split in four), the blocks of t whose
// centre is within innerTheta of the axis are read as their four quarters instead: fine blocks
// where the lobe is high and steep, coarse ones on its tail, a partition of the sphere either way.
glm::dvec3 filterTexel(const LevelTable& t, const LevelTable* fine, double innerTheta, glm::dvec3 axis, int ownFace,
                       const LobeWeights& lw, bool seamFix) {
  const glm::vec3 a(axis);
  const int n = t.n;
  const double wide = lw.theta + 1.4143 / n;
  const bool everywhere = wide >= 0.5 * conv::kPiD;
  const double c2 = everywhere ? 0.0 : std::pow(std::cos(wide), 2);
  const bool split = fine && !everywhere && innerTheta < 0.5 * conv::kPiD;
  const double c2in = split ? std::pow(std::cos(innerTheta), 2) : 0.0;
  Sums sums;
  for (int g = 0; g < 6; ++g) {
    if (!seamFix && g != ownFace) continue;
    const FacePlane& f = facePlanes()[size_t(g)];
    const double an = glm::dot(axis, f.n), au = glm::dot(axis, f.u), av = glm::dot(axis, f.v);
    int j0 = 0, j1 = n - 1;
    if (!everywhere && !coneRows(an, av, c2, n, j0, j1)) continue;
    for (int j = j0; j <= j1; ++j) {
      const double tc = 2.0 * (j + 0.5) / n - 1.0;
      int i0 = 0, i1 = n - 1;
      double lo, hi;
      if (!everywhere && (!coneChord(au, an + tc * av, 1.0 + tc * tc, c2, lo, hi) || !blockRange(lo, hi, n, i0, i1))) continue;
      int s0 = 1, s1 = 0;  // the blocks read as quarters
      if (split && coneChord(au, an + tc * av, 1.0 + tc * tc, c2in, lo, hi) && blockRange(lo, hi, n, s0, s1))
        s0 = std::max(s0, i0), s1 = std::min(s1, i1);
      if (s0 > s1) {
        addRow(t, g, j, i0, i1, a, lw, sums);
        continue;
      }
      if (i0 < s0) addRow(t, g, j, i0, s0 - 1, a, lw, sums);
      if (s1 < i1) addRow(t, g, j, s1 + 1, i1, a, lw, sums);
      for (int q = 0; q < 2; ++q) addRow(*fine, g, 2 * j + q, 2 * s0, 2 * s1 + 1, a, lw, sums);
    }
  }
  return sums.w > 0.0 ? sums.l / sums.w : glm::dvec3(0.0);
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
  const LobeWeights lw = lobeWeights(s.lobe, levelExponent(s, k));
  const int n = s.size >> k;
  std::vector<Image> faces(6, Image(n, n));
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) faces[f].at(i, j) = glm::vec3(filterTexel(t, nullptr, 0.0, texelDir(f, i, j, n), f, lw, s.seamFix));
  return faces;
}
}  // namespace

namespace {
// One lobe's filter from `box`: blocks of blocksPerSigma per sigma, and with innerSigmas > 0 those
// only within innerSigmas sigma of the axis and blocks twice as wide beyond.
struct LobeFilter {
  LobeFilter(const CubeTexture& box, Lobe lobe, double e, double blocksPerSigma, double innerSigmas)
      : tables(box), lw(lobeWeights(lobe, e)), inner(innerSigmas / std::sqrt(e)) {
    const LevelTable& t0 = tableForSigma(tables, 1.0 / std::sqrt(e), blocksPerSigma);
    const bool split = innerSigmas > 0 && tables.m + 1 <= int(std::log2(double(box.size()))) && box.size() % (2 << tables.m) == 0;
    if (split) coarse = blockTable(box, tables.omega, tables.m + 1);
    t = split ? &coarse : &t0;
    fine = split ? &t0 : nullptr;
  }
  LobeFilter(const LobeFilter&) = delete;  // t and fine point into its own tables
  glm::vec3 operator()(glm::dvec3 axis, int ownFace, bool seamFix) const {
    return glm::vec3(filterTexel(*t, fine, inner, axis, ownFace, lw, seamFix));
  }
  Tables tables;
  LevelTable coarse;
  const LevelTable* t = nullptr;
  const LevelTable* fine = nullptr;
  LobeWeights lw;
  double inner;
};
}  // namespace

std::vector<Image> prefilterLobe(const CubeTexture& box, Lobe lobe, double e, int n, bool seamFix, double blocksPerSigma,
                                 double innerSigmas) {
  if (n < 1 || n > box.size()) throw Error("glossy chain: a lobe's face side must be 1 to the source's");
  const LobeFilter filter(box, lobe, e, blocksPerSigma, innerSigmas);
  std::vector<Image> faces(6, Image(n, n));
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) faces[f].at(i, j) = filter(texelDir(f, i, j, n), f, seamFix);
  return faces;
}

Image prefilterLobeMap(const CubeTexture& box, Lobe lobe, double e, const mapping::MapSpec& map, int w, int h,
                       double blocksPerSigma, double innerSigmas) {
  if (w < 1 || h < 1) throw Error("glossy chain: a lobe's map must be at least 1 x 1");
  const LobeFilter filter(box, lobe, e, blocksPerSigma, innerSigmas);
  Image img(w, h);
#pragma omp parallel for schedule(dynamic, 1)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::vec3 d;
      map.uvToDir({(x + 0.5f) / w, (y + 0.5f) / h}, d);  // outside a map's valid area: the nearest direction
      img.at(x, y) = filter(glm::normalize(glm::dvec3(d)), cubeDirToFace(d).face, true);
    }
  return img;
}

double defaultBlocksPerSigma(int k) { return k == 1 ? 1.0 : k == 2 ? 2.0 : 4.0; }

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
