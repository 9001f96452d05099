// Prefiltered environment chains for glossy reflection (not a technique): the lobes, the
// glossiness -> mip-level mapping, a brute-force convolution (the reference) and a fast prefilter
// of a cube map. No GL: the chain is a CubeTexture, uploaded by GpuCubeTexture unchanged.
//
// The chain (Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; AMD
// CubeMapGen): level 0 is the source resampled at the base size (the mirror); level k >= 1 is the
// source convolved with a lobe of exponent e_k = e_top 4^(levels-1-k), i.e. of width
// sigma_k = 1/sqrt(e_k) radians, twice the previous level's, on a face half the size.
// Lookup for a lobe of exponent e: lod = 1 + 0.5 log2(e_1 / e), clamped to [0, levels-1]
// (exact at the levels' exponents; trilinear between; above e_1 it blends towards the mirror).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/params.h"
#include "mapping/cubemap.h"
#include "mapping/maps.h"

namespace shadelab::glossy {

// Phong: max(cos theta, 0)^e. Gauss: the angular Gaussian exp(-theta^2 / (2 sigma^2)),
// sigma = 1/sqrt(e) (the width at which cos^e ~ exp(-e theta^2 / 2) near the peak).
enum class Lobe { Gauss, Phong };
const char* lobeName(Lobe l);
Lobe parseLobe(const std::string& name);  // throws Error listing gauss, phong
double lobeWeight(Lobe l, double cosTheta, double e);
// Cosine below which the lobe is under 1e-9 of its peak (the brute force skips those texels).
double lobeCutCos(Lobe l, double e, double relWeight = 1e-9);

struct ChainSpec {
  int size = 256;         // face side of level 0
  int levels = 8;         // level k has face side size / 2^k
  Lobe lobe = Lobe::Phong;
  double topExponent = 1; // e of the last level
  bool seamFix = true;    // filter across faces (false: each face alone, lobe clipped at its edge)
};
double levelExponent(const ChainSpec& s, int k);  // k >= 1
// A chain has level 0, the mirror, and at least level 1, whose exponent places every lobe's
// lookup (lodForExponent): one level is no glossy chain.
inline constexpr int kMinChainLevels = 2;
// Why `levels` is no chain of faces of `size` ("1 levels: a glossy chain needs at least 2 ..."),
// or "" when it is one.
std::string chainLevelsProblem(int levels, int size);
void checkSpec(const ChainSpec& s);               // throws Error "glossy chain: " + chainLevelsProblem
// A chain's levels from a technique's parameters: `levels` as given, or its default lowered to
// what `size` holds (log2(size) + 1), so that every size in its range works with the default.
int chainLevels(const ParamValues& p);
// The documented mapping; twin in glsl/glossy/glossy_cube.glsl.
float lodForExponent(float e, float levelOneExponent, float maxLevel);

// The source at full resolution as a list of texels (direction, solid angle, radiance), double.
struct Source {
  std::vector<glm::dvec3> dir, radiance;
  std::vector<double> solidAngle;
};
Source equirectSource(const Image& equirect);  // equirectTexelSolidAngle weights
Source cubeSource(const CubeTexture& c, int level, int onlyFace = -1);

// Brute force: sum over every source texel of L w(d . axis) dOmega / sum of w dOmega.
glm::dvec3 bruteForce(const Source& src, glm::dvec3 axis, Lobe l, double e);

// Cube texture from explicit levels: levels[k][face], each face square, halving.
CubeTexture fromLevels(const std::vector<std::vector<Image>>& levels);
CubeTexture fromLevels(std::vector<std::vector<Image>>&& levels);  // moves the images in

// Fast prefilter of a cube map (filtering from a downsampled source). `box` is the source cube
// (its level 0 is used). Level k groups the base into blocks of 1, 2, 4 per sigma_k (levels 1, 2,
// >= 3), each with its exact solid angle, energy-kept mean radiance and luminance centroid (where
// the lobe is evaluated), and sums the lobe over the blocks inside its 4-sigma cone (the
// hemisphere at most for Phong), face by face: the cone's bounding rectangle on each face it
// reaches comes from samples of the cap (CubeMapGen's "filter extents"). Filtering is by
// direction, across faces, so both sides of an edge see the same neighbourhood and the seam
// disappears at every level; CubeMapGen's "edge fixup" (averaging a band of texels along each
// edge so hardware without seamless filtering shows no step) is then unneeded, as GL's seamless
// cube filtering does the bilinear across edges. seamFix = false filters each face alone (the
// lobe clipped at the face edge, renormalised): the classic seams.
CubeTexture prefilterFast(const CubeTexture& box, const ChainSpec& s);
// A source cube for prefilterLobe and prefilterLobeMap, with its block tables (its level 0 in
// blocks of 2^m x 2^m texels), each made once and kept for every lobe filtered from it: the
// accurate chain filters 21 lobes from one source cube, and a table of a 256^2 cube took
// 20 to 65 ms of CPU to make. One thread at a time.
class LobeSource {
 public:
  explicit LobeSource(const CubeTexture& box);
  ~LobeSource();
  LobeSource(const LobeSource&) = delete;
  const CubeTexture& box() const { return box_; }
  struct Cache;  // prefilter.cpp
  Cache& cache() const { return *cache_; }

 private:
  const CubeTexture& box_;
  std::unique_ptr<Cache> cache_;
};
// One lobe of exponent e on six faces of side n (at most the source's), filtered like the chain's
// levels from blocks of the source no wider than sigma / blocksPerSigma; with innerSigmas > 0 only
// within that many sigma of each texel's axis, and from blocks twice as wide beyond.
std::vector<Image> prefilterLobe(const CubeTexture& box, Lobe lobe, double e, int n, bool seamFix, double blocksPerSigma,
                                 double innerSigmas = 0);
std::vector<Image> prefilterLobe(const LobeSource& src, Lobe lobe, double e, int n, bool seamFix, double blocksPerSigma,
                                 double innerSigmas = 0);
// The tile filter's builds this CPU runs, by lanes a tile (16: AVX-512, 8: AVX2, 4: the
// baseline), widest first; the first is the one every prefilter uses. They give the same texels
// to the bit (a test holds them to it), and prefilterLobeBuild runs one of them.
std::vector<int> tileFilterBuilds();
std::vector<Image> prefilterLobeBuild(int lanes, const CubeTexture& box, Lobe lobe, double e, int n, bool seamFix,
                                      double blocksPerSigma, double innerSigmas = 0);
// The same lobe at the texel centres of a w x h image in a 2D layout (equirect, paraboloid:
// maps.h; outside its valid area, at the nearest direction), always across faces.
Image prefilterLobeMap(const CubeTexture& box, Lobe lobe, double e, const mapping::MapSpec& map, int w, int h,
                       double blocksPerSigma, double innerSigmas = 0);
Image prefilterLobeMap(const LobeSource& src, Lobe lobe, double e, const mapping::MapSpec& map, int w, int h,
                       double blocksPerSigma, double innerSigmas = 0);
// The GGX split sum's kernel at n = v = r, D(h) (r.l)+ of roughness alpha (split_sum.h), on six
// faces of side n, by the same filter over tiers of blocks: the finest no wider than alpha /
// perAlpha near the axis, each tier twice as wide beyond `ring` of its own block widths, the
// coarsest faces of kGgxTopBlocks at least, so that the kernel's whole hemisphere is summed.
struct GgxBlocks {
  double perAlpha = 4, ring = 4;
};
inline constexpr int kGgxTopBlocks = 8;
std::vector<Image> prefilterGgxLobe(const CubeTexture& box, double alpha, int n, const GgxBlocks& blocks = {});
// Blocks per sigma_k of the table level k filters from (the fast path's one accuracy knob: 1 at
// level 1, 2 at level 2, 4 beyond) and the settings --max-error chooses among.
double defaultBlocksPerSigma(int k);
inline constexpr double kBlocksPerSigmaChoices[] = {0.5, 1, 2, 4, 8};
// Per level, each setting's time (process CPU seconds) and relative RMSE against brute force on
// the same texels, and the cheapest that meets maxError (met = false: none did, the most accurate is taken).
struct LevelChoice {
  int level = 0;
  double exponent = 0;
  std::vector<double> blocksPerSigma, seconds, relRmse;
  int chosen = 0, samples = 0;
  bool met = false;
  double bruteSecondsPerTexel = 0;
};
struct TunedChain {
  CubeTexture chain;
  std::vector<LevelChoice> levels;  // 1 .. levels-1
};
TunedChain prefilterToError(const CubeTexture& box, const Source& src, const ChainSpec& s, double maxError,
                            int samples = 400, unsigned seed = 1);
// Time against brute-force error per level: each setting's CPU seconds and relative RMSE, * at
// the one chosen for maxError, d at the default (defaultBlocksPerSigma); one line per level.
// Printed by `prefilter --max-error` and by the glossy benchmark.
std::string levelChoiceTable(const TunedChain& t, double maxError);
// The same filter into a 2D layout (equirect, paraboloid: maps.h), to compare layouts: level k is
// aspectW n_k x aspectH n_k, n_k = size / 2^k, each texel the lobe around its centre's direction
// (from the cube's blocks, always across faces); level0 is the source resampled into the map.
Texture2D prefilterMap(const CubeTexture& box, const ChainSpec& s, const mapping::MapSpec& map, Image level0);
// The same chain by brute force over `src` at every texel centre (slow: small sizes only).
CubeTexture prefilterBrute(const CubeTexture& box, const Source& src, const ChainSpec& s);
// A chain against brute force over the source at texel centres: `samples` random texels per
// level k >= 1 (all where a level has fewer), or on the faces' border texels only (edgesOnly).
// The figures of core/diff.h (relRmse = sqrt(sum |a-b|^2 / sum |b|^2), per-texel relative max, p99).
struct LevelError {
  int level;
  double exponent, relRmse, maxRel, p99Rel;
  int samples;
  double bruteSecondsPerTexel;  // measured on these samples
};
std::vector<LevelError> compareWithBrute(const CubeTexture& chain, const Source& src, const ChainSpec& s,
                                         int samples, unsigned seed = 1, bool edgesOnly = false);
// Pooled relative RMSE over every level's samples.
double pooledRelRmse(const CubeTexture& chain, const Source& src, const ChainSpec& s, int samples, unsigned seed = 1);

// Direction through the centre of texel (i, j) of face `face` of an n x n face, normalised (GL's
// face table in double: cubeFaceToDir, core/cube_texture.h).
glm::dvec3 texelDir(int face, int i, int j, int n);

}  // namespace shadelab::glossy
