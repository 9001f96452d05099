#include "glossy/lobe_chain.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.h"
#include "core/rgb9e5.h"

namespace shadelab::glossy {

void checkSpec(const LobeChainSpec& s) {
  if (s.size < 2 || (s.size & (s.size - 1)))
    throw Error("glossy chain: the base size " + std::to_string(s.size) + " is not a power of two");
  if (s.interleave < 1 || s.interleave > kMaxInterleave)
    throw Error("glossy chain: interleave must be 1 to " + std::to_string(kMaxInterleave));
  if (!(s.topExponent >= s.lowExponent) || !(s.lowExponent > 0))
    throw Error("glossy chain: the top exponent must be at least the lowest, and both > 0");
  if (!(s.texelsPerSigma > 0) || !(s.wideTexelsPerSigma > 0)) throw Error("glossy chain: texels per sigma must be > 0");
  if (s.wideFrom < 1 || s.wideFrom >= lobeCount(s)) throw Error("glossy chain: the wide group must start within the lobes, after lobe 0");
  if (lobeCount(s) < 2) throw Error("glossy chain: the top and lowest exponents must span at least two lobes");
}

double lobeExponent(const LobeChainSpec& s, int j) { return s.topExponent * std::pow(4.0, -double(j) / s.interleave); }

int lobeCount(const LobeChainSpec& s) {
  int j = 0;
  while (lobeExponent(s, j) > s.lowExponent * (1 + 1e-9)) ++j;
  return j + 1;
}

namespace {
// Blocks of the source per lobe sigma the lobes are filtered from, at least: 4 (against brute
// force over the source, the filter of e = 1024 and 362 alone read studio 1.04% and 0.62% off
// with 2, 0.03% with 4; the wide lobes read studio at e = 64 2.1% off instead of 1.2%). The sharp
// lobes use those blocks within kSharpInnerSigmas sigma of each axis and blocks twice as wide
// beyond: 0.09% and 0.05% off there, in three quarters of the time.
constexpr double kSharpBlocksPerSigma = 4, kWideBlocksPerSigma = 4, kSharpInnerSigmas = 2.5;

// The first lobe of sub-chain c, and its texels per sigma.
int firstLobe(const LobeChainSpec& s, int c) { return c < s.interleave ? c : s.wideFrom + c - s.interleave; }
}  // namespace

int subChainTopSize(const LobeChainSpec& s, int c) {
  const double rho = c < s.interleave ? s.texelsPerSigma : s.wideTexelsPerSigma;
  return std::max(1, int(std::ceil(2.0 * rho * std::sqrt(lobeExponent(s, firstLobe(s, c))) - 1e-9)));
}

int lobeSourceSize(const LobeChainSpec& s) {
  int n = s.size;
  for (int c = 0; c < 2 * s.interleave; ++c)
    while (n < subChainTopSize(s, c)) n *= 2;
  return n;
}

// One source for the whole sharp group, at kSharpBlocksPerSigma texels across lobe 0's sigma:
// the other sub-chains' lobes get blocks finer than that. A source per sub-chain at that many
// texels across its own top lobe's sigma put sunrise's sun on a coarser texel (1.07% off at
// e = 512, 0.86% with the one source); weighing 2 x 2-texel blocks of a finer source at their
// luminance centroid instead read studio 1.05% off there (0.69% with the one source).
int sharpSourceSize(const LobeChainSpec& s) {
  int n = int(std::ceil(2.0 * kSharpBlocksPerSigma * std::sqrt(lobeExponent(s, 0)) - 1e-9));
  for (int c = 0; c < s.interleave; ++c) n = std::max(n, subChainTopSize(s, c));
  return (n + 3) / 4 * 4;  // blocks of 1, 2 and 4 texels tile it (two levels, each with blocks twice as wide)
}

size_t LobeChain::bytes() const {
  size_t b = mirror.bytes();
  for (const CubeTexture& c : sub) b += c.bytes();
  return b;
}

namespace {
// Every texel to RGB9_E5 after dividing by the chain's unscale (the least power of two >= 1 that
// brings the brightest source texel within range; a filtered texel is never brighter).
void quantiseChain(LobeChain& c) {
  float peak = 0.0f;
  for (const Texture2D& f : c.mirror.faces)
    for (const glm::vec3& p : f.levels[0].pixels) peak = std::max({peak, p.r, p.g, p.b});
  c.unscale = 1.0f;
  while (peak / c.unscale > kRgb9e5Max) c.unscale *= 2.0f;
  const auto each = [&](CubeTexture& t) {
    for (Texture2D& f : t.faces) {
      f.format = TexelFormat::Rgb9e5;
      for (Image& l : f.levels)
        for (glm::vec3& p : l.pixels) p = quantiseRgb9e5(p / c.unscale);
    }
  };
  each(c.mirror);
  for (CubeTexture& t : c.sub) each(t);
}
}  // namespace

LobeChain prefilterLobeChain(const std::function<CubeTexture(int)>& sourceAt, const CubeTexture& mirror, const LobeChainSpec& s, bool quantise) {
  checkSpec(s);
  if (mirror.size() != s.size) throw Error("glossy chain: the mirror cube is not of the chain's size");
  LobeChain out;
  out.topExponent = s.topExponent, out.interleave = s.interleave, out.count = lobeCount(s), out.wideFrom = s.wideFrom;
  std::vector<std::vector<Image>> top(1);
  for (int f = 0; f < 6; ++f) top[0].push_back(mirror.faces[f].levels[0]);
  out.mirror = fromLevels(std::move(top));
  // Each group's source, made once (one for both where their sizes agree).
  const int sharpN = sharpSourceSize(s), wideN = lobeSourceSize(s);
  const CubeTexture sharpSource = sourceAt(sharpN);
  const CubeTexture wideOwn = wideN == sharpN ? CubeTexture() : sourceAt(wideN);
  const CubeTexture& wideSource = wideN == sharpN ? sharpSource : wideOwn;
  if (sharpSource.size() != sharpN || wideSource.size() != wideN) throw Error("glossy chain: a source cube is not of the size asked");
  for (int c = 0; c < 2 * s.interleave; ++c) {
    const bool sharp = c < s.interleave;
    const CubeTexture& box = sharp ? sharpSource : wideSource;
    std::vector<std::vector<Image>> levels;
    const int end = sharp ? s.wideFrom : out.count;
    int n = subChainTopSize(s, c);
    for (int j = firstLobe(s, c); j < end; j += s.interleave, n = std::max(n / 2, 1))
      levels.push_back(sharp ? prefilterLobe(box, s.lobe, lobeExponent(s, j), n, s.seamFix, kSharpBlocksPerSigma, kSharpInnerSigmas)
                             : prefilterLobe(box, s.lobe, lobeExponent(s, j), n, s.seamFix, kWideBlocksPerSigma));
    if (levels.empty()) throw Error("glossy chain: a sub-chain holds no lobe (too few lobes for the groups)");
    out.sub.push_back(fromLevels(std::move(levels)));
  }
  if (quantise) quantiseChain(out);
  return out;
}

LobeBlend lobeBlend(float e, float topExponent, int interleave, int count, int wideFrom) {
  // x: the lobe index of e, continuous; x in [-1, 0) blends the mirror (x = -1) with lobe 0.
  const float x = std::clamp(float(interleave) * 0.5f * std::log2(topExponent / e), -1.0f, float(count - 1));
  const auto place = [&](int j, int& sub, float& level) {
    const bool wide = j >= wideFrom;
    const int i = wide ? j - wideFrom : j;
    sub = i % interleave + (wide ? interleave : 0), level = float(i / interleave);
  };
  LobeBlend b{};
  if (x < 0.0f) {
    b.sub0 = -1, place(0, b.sub1, b.level1), b.t = 1.0f + x;
    return b;
  }
  const int j = std::min(int(std::floor(x)), count - 2);
  place(j, b.sub0, b.level0), place(j + 1, b.sub1, b.level1), b.t = x - float(j);
  return b;
}

glm::vec3 lobeChainLookup(const LobeChain& c, glm::vec3 dir, float e) {
  const LobeBlend b = lobeBlend(e, float(c.topExponent), c.interleave, c.count, c.wideFrom);
  const glm::vec3 a = b.sub0 < 0 ? c.mirror.sampleLod(dir, 0.0f) : c.sub[size_t(b.sub0)].sampleLod(dir, b.level0);
  const glm::vec3 z = c.sub[size_t(b.sub1)].sampleLod(dir, b.level1);
  return (a + b.t * (z - a)) * c.unscale;
}

}  // namespace shadelab::glossy
