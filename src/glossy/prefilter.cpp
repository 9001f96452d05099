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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)  // the wider builds use #pragma GCC target (GCC)
#include <immintrin.h>
#endif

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

glm::dvec3 texelDir(int face, int i, int j, int n) {
  return glm::normalize(cubeFaceToDir(face, 2.0 * (i + 0.5) / n - 1.0, 2.0 * (j + 0.5) / n - 1.0));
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
      const glm::dvec3 n = cubeFaceToDir(g, 0.0, 0.0);
      p[size_t(g)] = {n, cubeFaceToDir(g, 1.0, 0.0) - n, cubeFaceToDir(g, 0.0, 1.0) - n};
    }
    return p;
  }();
  return planes;
}

// Where the line z of a face plane, p = p0 + z w with |p|^2 = z^2 + k and a.p = az z + b, is
// inside the convex cone a.p >= c |p| (c = sqrt(c2) > 0): the roots of
// (az z + b)^2 - c2 (z^2 + k), on the side where a.p >= 0 (squaring adds the opposite cone).
// The cone and the line are convex, so the answer is one interval; false when it is empty.
inline __attribute__((always_inline)) bool coneChord(double az, double b, double k, double c2, double& lo, double& hi) {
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
inline __attribute__((always_inline)) bool blockRange(double lo, double hi, int n, int& i0, int& i1) {
  i0 = std::max(0, int(std::ceil((std::max(lo, -2.0) + 1.0) * 0.5 * n - 0.5)));
  i1 = std::min(n - 1, int(std::floor((std::min(hi, 2.0) + 1.0) * 0.5 * n - 0.5)));
  return i0 <= i1;
}

// The rows of a face the cone cos^2 = c2 reaches, as block indices of an n-block face: where a
// row's chord quadratic has real roots, (1 - an^2 - c2) t^2 + 2 an av t + (1 - av^2 - c2) >= 0.
inline __attribute__((always_inline)) bool coneRows(double an, double av, double c2, int n, int& j0, int& j1) {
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

// The GGX split sum's kernel at n = v = r (split_sum.h): D(h) (r.l)+ with (r.h)^2 = (1 + r.l) / 2,
// so D is proportional to 1 / (a^2 + (1 - a^2) x / 2)^2 at x = 1 - r.l: radial about r, 0 past
// its hemisphere, evaluated as it stands (no table: its peak is a^-4 and its tail falls as x^-2;
// prefilter_tile.inc's weightAt).
struct GgxWeights {
  double theta = 0.5 * conv::kPiD;
  float a2 = 1, b = 0;
};

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps": the kernel-weighted
// mean of the blocks, for a tile of axes at once (neighbouring texels, one a lane): each block's
// centroid, radiance and solid angle are read once for the tile, and every operation is a lane
// wide. The kernel W is radial in x = 1 - cos(angle to the axis) = |a - d|^2 / 2 (exact in float
// near the peak, unlike 1 - dot), evaluated at the block's luminance centroid; it is 0 past its
// cone (W::theta), so reading blocks outside a lane's own cone adds exact zeros and changes
// nothing: a lane's texel is the same in a tile of any size. The blocks read are those of the
// coarsest tier whose centre is inside the union of the lanes' cones widened by a block's
// half-diagonal (which bounds the angle to any point of the block: projecting a face plane onto
// the sphere shrinks distances), row by row from the cone's chord of each row, so no block of a
// cone is missed. A block of a tier T > 0 near a lane's axis (Tier::cosIn) is read for that lane
// as its four quarters from tier T - 1, recursively: fine blocks where the kernel is high and
// steep, coarse ones on its tail, a partition of the sphere for every lane. One build per
// instruction set (prefilter_tile.inc), chosen once by the CPU: tiles of 4 x 4 texels with
// AVX-512, 4 x 2 with AVX2, 2 x 2 otherwise: a wider tile reads each block once for more texels
// (glossy-cube's accurate chain, rendered on an AMD EPYC: 2.6 s of CPU with 4 x 4 tiles, 3.3 s
// with 4 x 2, 4.5 s with 2 x 2, its lobes the same to the bit).
namespace isa4 {
#define SHADELAB_TILE_LANES 4
#include "glossy/prefilter_tile.inc"
#undef SHADELAB_TILE_LANES
}  // namespace isa4
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#pragma GCC target("avx2")
namespace isa8 {
#define SHADELAB_TILE_LANES 8
#include "glossy/prefilter_tile.inc"
#undef SHADELAB_TILE_LANES
}  // namespace isa8
#pragma GCC pop_options
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#pragma GCC target("avx512f,avx2")
namespace isa16 {
#define SHADELAB_TILE_LANES 16
#include "glossy/prefilter_tile.inc"
#undef SHADELAB_TILE_LANES
}  // namespace isa16
#pragma GCC pop_options
#endif

// The CPU's build: its tile (tw x th texels, lane q at (q % tw, q / tw)) and entry points.
struct TileKernels {
  int tw, th;
  decltype(&isa4::tileLobe) lobe;
  decltype(&isa4::tileGgx) ggx;
  int lanes() const { return tw * th; }
  void run(const Tier* t, int top, const LobeWeights& w, const glm::dvec3* a, int f, bool seamFix, glm::dvec3* o) const {
    lobe(t, top, w, a, f, seamFix, o);
  }
  void run(const Tier* t, int top, const GgxWeights& w, const glm::dvec3* a, int f, bool seamFix, glm::dvec3* o) const {
    ggx(t, top, w, a, f, seamFix, o);
  }
};
constexpr int kMaxLanes = 16;
// The builds this CPU runs, widest first.
const std::vector<TileKernels>& tileBuilds() {
  static const std::vector<TileKernels> k = [] {
    std::vector<TileKernels> b;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) b.push_back({4, 4, isa16::tileLobe, isa16::tileGgx});
    if (__builtin_cpu_supports("avx2")) b.push_back({4, 2, isa8::tileLobe, isa8::tileGgx});
#endif
    b.push_back({2, 2, isa4::tileLobe, isa4::tileGgx});
    return b;
  }();
  return k;
}
const TileKernels& tileKernels() { return tileBuilds().front(); }

// Every texel of six n x n faces by tiles (a face's last rows and columns, where the tile does
// not divide n, as tiles whose spare lanes repeat a texel), by build k.
template <class W>
std::vector<Image> filterFaces(const Tier* tiers, int top, const W& w, int n, bool seamFix, const TileKernels& k = tileKernels()) {
  std::vector<Image> faces(6, Image(n, n));
  const int tilesX = (n + k.tw - 1) / k.tw, tilesY = (n + k.th - 1) / k.th;
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int f = 0; f < 6; ++f)
    for (int tj = 0; tj < tilesY; ++tj)
      for (int ti = 0; ti < tilesX; ++ti) {
        glm::dvec3 axis[kMaxLanes], out[kMaxLanes];
        for (int q = 0; q < k.lanes(); ++q)
          axis[q] = texelDir(f, std::min(k.tw * ti + q % k.tw, n - 1), std::min(k.th * tj + q / k.tw, n - 1), n);
        k.run(tiers, top, w, axis, f, seamFix, out);
        for (int q = 0; q < k.lanes(); ++q) {
          const int i = k.tw * ti + q % k.tw, j = k.th * tj + q / k.tw;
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

std::vector<int> tileFilterBuilds() {
  std::vector<int> lanes;
  for (const TileKernels& k : tileBuilds()) lanes.push_back(k.lanes());
  return lanes;
}

std::vector<Image> prefilterLobeBuild(int lanes, const CubeTexture& box, Lobe lobe, double e, int n, bool seamFix,
                                      double blocksPerSigma, double innerSigmas) {
  const LobeSource src(box);
  if (n < 1 || n > box.size()) throw Error("glossy chain: a lobe's face side must be 1 to the source's");
  for (const TileKernels& k : tileBuilds())
    if (k.lanes() == lanes) {
      const LobeFilter filter(src, lobe, e, blocksPerSigma, innerSigmas);
      return filterFaces(filter.tiers, filter.top, filter.lw, n, seamFix, k);
    }
  throw Error("glossy chain: no tile filter build of " + std::to_string(lanes) + " lanes on this CPU");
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
  const TileKernels& k = tileKernels();
  const int tilesX = (w + k.tw - 1) / k.tw, tilesY = (h + k.th - 1) / k.th;
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX; ++tx) {
      glm::dvec3 axis[kMaxLanes], out[kMaxLanes];
      for (int q = 0; q < k.lanes(); ++q) {
        const int x = std::min(k.tw * tx + q % k.tw, w - 1), y = std::min(k.th * ty + q / k.tw, h - 1);
        glm::vec3 d;
        map.uvToDir({(x + 0.5f) / w, (y + 0.5f) / h}, d);  // outside a map's valid area: the nearest direction
        axis[q] = glm::normalize(glm::dvec3(d));
      }
      k.run(filter.tiers, filter.top, filter.lw, axis, 0, true, out);
      for (int q = 0; q < k.lanes(); ++q) {
        const int x = k.tw * tx + q % k.tw, y = k.th * ty + q / k.tw;
        if (x < w && y < h) img.at(x, y) = glm::vec3(out[q]);
      }
    }
  return img;
}

double defaultBlocksPerSigma(int k) { return k == 1 ? 1.0 : k == 2 ? 2.0 : 4.0; }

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
