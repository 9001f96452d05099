// The accurate glossy chain (not a technique): more lobes than resolutions, each lobe on faces
// fine enough for its width. The seed's chain (prefilter.h) puts one lobe on each mip level, its
// exponent 4x the next's and its face half the size, so each level has about one texel per lobe
// width and a lookup between levels blends lobes whose widths differ 2x; both err by several
// percent on a small bright source (a sun), where the prefiltered radiance is the lobe itself.
//
// Here lobe j has e_j = e_0 / q^j, q = 4^(1/m), j = 0 .. count-1 (down to e <= lowExponent). The
// lobes are stored in two groups of m sub-chains, sharp (j < wideFrom) and wide: lobe j of a group
// is level i / m of the group's sub-chain i % m, i = j - the group's first lobe. Within a
// sub-chain the exponent falls 4x a level and the face halves, so each keeps its texels per lobe
// width; the wide group has more of them (a coarse face errs most: at e = 1, bilinear lookups on
// 6^2 faces read 1.8% off on studio, on 16^2 0.3%), which costs few bytes there. The lookup blends
// two neighbouring lobes (widths sqrt(q) apart); above e_0 lobe 0 with the mirror (the source at
// `size`), reached at q e_0. A sub-chain's top face has the least side n (any n: GL 3.3 and GLES
// 3.0 mip non-power-of-two textures, halving with floor) with texelsPerSigma texels (2/n rad each
// at a face centre) across sigma = 1/sqrt(e). The sharp group is filtered from one source cube of
// sharpSourceSize() (4 texels across lobe 0's sigma, so every sharp lobe is filtered from blocks
// of sigma / 4 or finer near its axis), the wide group from one of lobeSourceSize(), the least
// power of two at least as fine as every top face; the sharp group's other top lobes each from
// the lobe before, with the seam fix (lobe_chain.cpp, makeLobes).
// In a 2D layout (spec.map: equirect, paraboloid) the lobes and the mirror are images of
// aspectW n x aspectH n, each level GL's floor halving of the one above, and n is the least with
// texelsPerSigma texels across sigma where the layout's texels are widest (mapTexelWidth()); a
// lat-long's n is rounded up so that every level halves exactly.
// Texels are stored as GL's RGB9_E5 (4 bytes, 9-bit mantissas: at most 0.2% off; core/rgb9e5.h),
// scaled by a power of two when the source exceeds its range.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/cube_texture.h"
#include "glossy/prefilter.h"
#include "mapping/maps.h"

namespace shadelab::glossy {

inline constexpr int kMaxInterleave = 8;
inline constexpr int kShaderInterleave = 4;  // the shader's sub-chains a group (kLobeInterleave there)
// A 2D layout's texels across sigma where its texels are widest, read by Catmull-Rom: sharp and
// wide lobes. Measured against brute force (4096 directions, size 128): sunrise read 0.84% off at
// worst (e = 1) with 1.64 and 4.2 in the lat-long, and 0.89% (e = 512, its sun on a paraboloid's
// coarse centre) with 1.6 and 4; at e = 1, 1.36% with a wide 3 and 0.94% with 4.
inline constexpr double kMapTexelsPerSigma = 1.6, kMapWideTexelsPerSigma = 4.0;

struct LobeChainSpec {
  int size = 128;              // the mirror's face side (the lobes' faces follow texelsPerSigma)
  Lobe lobe = Lobe::Phong;
  double topExponent = 1024;   // e_0, the narrowest lobe
  double lowExponent = 1;      // the widest lobe has e <= this
  int interleave = 4;          // m: lobes per factor 4 of exponent, one sub-chain each
  double texelsPerSigma = 3.1;  // at a face centre, sharp lobes
  int wideFrom = 8;             // the first wide lobe (e_8 = 64 for e_0 = 1024, m = 4)
  double wideTexelsPerSigma = 6;
  bool seamFix = true;
  const mapping::MapSpec* map = nullptr;  // a 2D layout for the mirror and the lobes; null: cube faces
};
void checkSpec(const LobeChainSpec& s);  // throws Error
// The spec of a technique's `accurate` chain from its parameters (size, lobe, texels_per_sigma),
// with the shader's interleave; each technique adds its layout's own settings.
LobeChainSpec lobeChainSpec(const ParamValues& p);
// The chain in layout m at glossy-map's defaults (kMapTexelsPerSigma, kMapWideTexelsPerSigma).
LobeChainSpec mapLobeChainSpec(const mapping::MapSpec& m, int size);

struct LobeChain {
  CubeTexture mirror;
  std::vector<CubeTexture> sub;  // 2 interleave sub-chains: the sharp group's, then the wide group's
  Texture2D mirrorMap;           // in a 2D layout: the mirror and the sub-chains there instead
  std::vector<Texture2D> subMaps;
  double topExponent = 1024;
  int interleave = 4, count = 0, wideFrom = 8;
  float unscale = 1;  // texels hold radiance / unscale, a power of two that keeps them in RGB9_E5's range
  size_t bytes() const;
};
double lobeExponent(const LobeChainSpec& s, int j);
int lobeCount(const LobeChainSpec& s);
int subChainTopSize(const LobeChainSpec& s, int c);  // c < 2 interleave; in a 2D layout its n
// Radians across a layout's widest texel (the square root of its largest texel solid angle) times
// n, for an aspectW n x aspectH n image (pi for equirect: its equator's texels).
double mapTexelWidth(const mapping::MapSpec& m);
int lobeSourceSize(const LobeChainSpec& s);
int sharpSourceSize(const LobeChainSpec& s);  // a multiple of 4

// sourceAt(n): the environment as a cube of side n (level 0 is used), asked for once a group (once
// in all where both groups' sizes agree); `mirror` at s.size.
LobeChain prefilterLobeChain(const std::function<CubeTexture(int)>& sourceAt, const CubeTexture& mirror, const LobeChainSpec& s,
                             bool quantise = true);
// prefilterLobeChain in two steps: the lobes alone (the unquantised sub-chains), which s.size
// changes only through the sources' sizes (lobesKey), then the chain of those and the mirror.
std::vector<CubeTexture> prefilterLobes(const std::function<CubeTexture(int)>& sourceAt, const LobeChainSpec& s);
LobeChain assembleLobeChain(const CubeTexture& mirror, std::vector<CubeTexture> sub, const LobeChainSpec& s, bool quantise = true);
// What prefilterLobes reads of s (a cube chain's spec), as text: specs with equal keys have equal lobes.
std::string lobesKey(const LobeChainSpec& s);
// In s.map's layout, `mirror` the source there at aspectW size x aspectH size.
LobeChain prefilterLobeMapChain(const std::function<CubeTexture(int)>& sourceAt, Image mirror, const LobeChainSpec& s,
                                bool quantise = true);

// Where exponent e is looked up: two lobes (or lobe 0 and the mirror) and the weight of the second.
struct LobeBlend {
  int sub0, sub1;        // sub-chains; -1: the mirror
  float level0, level1;  // their levels
  float t;               // the second's weight
};
LobeBlend lobeBlend(float e, float topExponent, int interleave, int count, int wideFrom);  // lobe_blend.cpp
// The lookup; twin in glsl/glossy/lobe_chain.glsl.
glm::vec3 lobeChainLookup(const LobeChain& c, glm::vec3 dir, float e);
// The lookup in a 2D layout at the map's uv of dir, each lobe read by catmullRomTap (both in
// lobe_map.cpp); twin in glsl/glossy/lobe_map.glsl.
glm::vec3 lobeMapLookup(const LobeChain& c, const mapping::MapSpec& map, glm::vec3 dir, float e);
// Level `level` of t at uv by Catmull-Rom (4 x 4 texels; negatives to 0). A lat-long's texels
// are pi / n tall at every latitude: read bilinearly, its lobes at 3.8 texels across sigma took
// 4.5 MB and read up to 1.08% off on sunrise and studio; the cubic reads within 1% at about 2.
// With REPEAT in s the rows continue across the poles.
glm::vec3 catmullRomTap(const Texture2D& t, int level, glm::vec2 uv);

}  // namespace shadelab::glossy
