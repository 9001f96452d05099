#include "glossy/lobe_chain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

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

LobeChainSpec lobeChainSpec(const ParamValues& p) {
  LobeChainSpec s;
  s.size = p.integer("size");
  s.lobe = parseLobe(p.choice("lobe"));
  s.texelsPerSigma = p.real("texels_per_sigma");
  s.interleave = kShaderInterleave;
  return s;
}

LobeChainSpec mapLobeChainSpec(const mapping::MapSpec& m, int size) {
  LobeChainSpec s;
  s.size = size;
  s.map = &m;
  s.texelsPerSigma = kMapTexelsPerSigma, s.wideTexelsPerSigma = kMapWideTexelsPerSigma;
  s.interleave = kShaderInterleave;
  return s;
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
// A lobe filtered from the lobe before reads each of its texels (more blocks per sigma than any
// face holds).
constexpr double kCascadeBlocksPerSigma = 1e6;

// The first lobe of sub-chain c, and its texels per sigma.
int firstLobe(const LobeChainSpec& s, int c) { return c < s.interleave ? c : s.wideFrom + c - s.interleave; }
}  // namespace

double mapTexelWidth(const mapping::MapSpec& m) {
  constexpr int n = 64;
  return std::sqrt(mapping::uniformity(m, m.aspectW * n, m.aspectH * n).maxSolidAngle) * n;
}

namespace {
int subChainLevels(const LobeChainSpec& s, int c) {
  const int end = c < s.interleave ? s.wideFrom : lobeCount(s);
  return std::max(0, (end - firstLobe(s, c) + s.interleave - 1) / s.interleave);
}
}  // namespace

int subChainTopSize(const LobeChainSpec& s, int c) {
  const double rho = c < s.interleave ? s.texelsPerSigma : s.wideTexelsPerSigma;
  const double width = s.map ? mapTexelWidth(*s.map) : 2.0;  // a cube face's centre texel: 2 / n
  const int n = std::max(1, int(std::ceil(width * rho * std::sqrt(lobeExponent(s, firstLobe(s, c))) - 1e-9)));
  if (!s.map || s.map->wrapS != Wrap::Repeat) return n;
  // In a lat-long every level halves exactly, so its width is even and the texel across a pole
  // (u + 1/2) is a texel centre.
  const int step = 1 << std::max(0, subChainLevels(s, c) - 1);
  return (n + step - 1) / step * step;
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
  size_t b = mirror.bytes() + mirrorMap.bytes();
  for (const CubeTexture& c : sub) b += c.bytes();
  for (const Texture2D& m : subMaps) b += m.bytes();
  return b;
}

namespace {
// Every texel to RGB9_E5 after dividing by the chain's unscale (the least power of two >= 1 that
// brings the brightest texel within range).
void quantiseChain(LobeChain& c) {
  std::vector<Texture2D*> all;
  for (Texture2D& f : c.mirror.faces) all.push_back(&f);
  for (CubeTexture& t : c.sub)
    for (Texture2D& f : t.faces) all.push_back(&f);
  if (!c.mirrorMap.levels.empty()) all.push_back(&c.mirrorMap);
  for (Texture2D& m : c.subMaps) all.push_back(&m);
  // Every level's texels as one list of images, shared out among the threads (each texel on its own).
  std::vector<Image*> images;
  for (Texture2D* t : all) {
    t->format = TexelFormat::Rgb9e5;
    for (Image& l : t->levels) images.push_back(&l);
  }
  const int count = int(images.size());
  float peak = 0.0f;
#pragma omp parallel for reduction(max : peak) schedule(dynamic, 1)
  for (int i = 0; i < count; ++i)
    for (const glm::vec3& p : images[size_t(i)]->pixels) peak = std::max({peak, p.r, p.g, p.b});
  c.unscale = 1.0f;
  while (peak / c.unscale > kRgb9e5Max) c.unscale *= 2.0f;
  const float unscale = c.unscale;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < count; ++i)
    for (glm::vec3& p : images[size_t(i)]->pixels) p = quantiseRgb9e5(p / unscale);
}

// Each group's source, made once (one for both where their sizes agree), with its block tables.
struct Sources {
  Sources(const std::function<CubeTexture(int)>& sourceAt, const LobeChainSpec& s)
      : sharpN(sharpSourceSize(s)), wideN(lobeSourceSize(s)), sharp(sourceAt(sharpN)) {
    if (wideN != sharpN) wideOwn = sourceAt(wideN);
    if (sharp.size() != sharpN || wideCube().size() != wideN) throw Error("glossy chain: a source cube is not of the size asked");
    sharpTables = std::make_unique<LobeSource>(sharp);
    if (wideN != sharpN) wideTables = std::make_unique<LobeSource>(wideOwn);
  }
  const CubeTexture& wideCube() const { return wideN == sharpN ? sharp : wideOwn; }
  const LobeSource& wide() const { return wideN == sharpN ? *sharpTables : *wideTables; }
  int sharpN, wideN;
  CubeTexture sharp, wideOwn;
  std::unique_ptr<LobeSource> sharpTables, wideTables;
};

// Sub-chain c's lobes in order, each made by level(box, e, k, blocksPerSigma, innerSigmas), k its level.
template <class Level>
void eachLobe(const LobeChainSpec& s, int count, const Sources& src, int c, Level level) {
  const bool sharp = c < s.interleave;
  const LobeSource& box = sharp ? *src.sharpTables : src.wide();
  const int end = sharp ? s.wideFrom : count;
  int k = 0;
  for (int j = firstLobe(s, c); j < end; j += s.interleave, ++k)
    sharp ? level(box, lobeExponent(s, j), k, kSharpBlocksPerSigma, kSharpInnerSigmas) : level(box, lobeExponent(s, j), k, kWideBlocksPerSigma, 0.0);
  if (k == 0) throw Error("glossy chain: a sub-chain holds no lobe (too few lobes for the groups)");
}

LobeChain emptyChain(const LobeChainSpec& s) {
  LobeChain out;
  out.topExponent = s.topExponent, out.interleave = s.interleave, out.count = lobeCount(s), out.wideFrom = s.wideFrom;
  return out;
}

// prefilterLobes and assembleLobeChain for a spec already checked (checkSpec, cube faces).
std::vector<CubeTexture> makeLobes(const std::function<CubeTexture(int)>& sourceAt, const LobeChainSpec& s) {
  const int count = lobeCount(s);
  const Sources src(sourceAt, s);
  std::vector<CubeTexture> sub;
  for (int c = 0; c < 2 * s.interleave; ++c) {
    std::vector<std::vector<Image>> levels;
    const int n = subChainTopSize(s, c);
    eachLobe(s, count, src, c, [&](const LobeSource& box, double e, int k, double rho, double inner) {
      if (k == 0 && c > 0 && c < s.interleave && s.seamFix) {
        // The sharp group's top lobes after lobe 0 from the lobe before (its top level): that lobe
        // is smooth at its own width, so its texels sum the kernel of 1 / e_K = 1 / e - 1 / e_before
        // closely. Against brute force over the full map (200 texels a lobe) sunrise read e = 724,
        // 512, 362 0.10%, 0.08%, 0.04% off (0.37%, 0.09%, 0.03% from the source's blocks), city
        // 0.08%, 0.02%, 0.09% (0.35%, 0.05%, 0.13%), in a third of the time. Cascaded on to the
        // next levels, on faces half as fine, sunrise's e = 90 read 1.35% off: those are filtered as lobe 0 is.
        const double before = lobeExponent(s, firstLobe(s, c) - 1);
        std::vector<std::vector<Image>> top(1);
        for (int f = 0; f < 6; ++f) top[0].push_back(sub.back().faces[f].levels[0]);
        const CubeTexture prev = fromLevels(std::move(top));
        levels.push_back(prefilterLobe(LobeSource(prev), s.lobe, 1.0 / (1.0 / e - 1.0 / before), n, true, kCascadeBlocksPerSigma, 0));
        return;
      }
      levels.push_back(prefilterLobe(box, s.lobe, e, std::max(n >> k, 1), s.seamFix, rho, inner));
    });
    sub.push_back(fromLevels(std::move(levels)));
  }
  return sub;
}

LobeChain assemble(const CubeTexture& mirror, std::vector<CubeTexture> sub, const LobeChainSpec& s, bool quantise) {
  if (mirror.size() != s.size) throw Error("glossy chain: the mirror cube is not of the chain's size");
  if (sub.size() != size_t(2 * s.interleave)) throw Error("glossy chain: the lobes are not the spec's sub-chains");
  LobeChain out = emptyChain(s);
  std::vector<std::vector<Image>> top(1);
  for (int f = 0; f < 6; ++f) top[0].push_back(mirror.faces[f].levels[0]);
  out.mirror = fromLevels(std::move(top));
  out.sub = std::move(sub);
  if (quantise) quantiseChain(out);
  return out;
}

void checkCubeSpec(const LobeChainSpec& s) {
  checkSpec(s);
  if (s.map) throw Error("glossy chain: a chain in a 2D layout is made by prefilterLobeMapChain");
}
}  // namespace

std::vector<CubeTexture> prefilterLobes(const std::function<CubeTexture(int)>& sourceAt, const LobeChainSpec& s) {
  checkCubeSpec(s);
  return makeLobes(sourceAt, s);
}

LobeChain assembleLobeChain(const CubeTexture& mirror, std::vector<CubeTexture> sub, const LobeChainSpec& s, bool quantise) {
  checkCubeSpec(s);
  return assemble(mirror, std::move(sub), s, quantise);
}

// The spec checked once, and the mirror's size before the lobes are made.
LobeChain prefilterLobeChain(const std::function<CubeTexture(int)>& sourceAt, const CubeTexture& mirror, const LobeChainSpec& s, bool quantise) {
  checkCubeSpec(s);
  if (mirror.size() != s.size) throw Error("glossy chain: the mirror cube is not of the chain's size");
  return assemble(mirror, makeLobes(sourceAt, s), s, quantise);
}

std::string lobesKey(const LobeChainSpec& s) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "lobes lobe=%d top=%.17g low=%.17g m=%d rho=%.17g wide_from=%d wide_rho=%.17g seam_fix=%d sources=%d,%d",
                int(s.lobe), s.topExponent, s.lowExponent, s.interleave, s.texelsPerSigma, s.wideFrom, s.wideTexelsPerSigma,
                int(s.seamFix), sharpSourceSize(s), lobeSourceSize(s));
  return buf;
}

LobeChain prefilterLobeMapChain(const std::function<CubeTexture(int)>& sourceAt, Image mirror, const LobeChainSpec& s, bool quantise) {
  checkSpec(s);
  if (!s.map) throw Error("glossy chain: prefilterLobeMapChain needs a 2D layout");
  const mapping::MapSpec& m = *s.map;
  if (mirror.width != m.aspectW * s.size || mirror.height != m.aspectH * s.size)
    throw Error("glossy chain: the mirror image is not the layout's at the chain's size");
  LobeChain out = emptyChain(s);
  out.mirrorMap.wrapS = m.wrapS, out.mirrorMap.wrapT = m.wrapT;
  out.mirrorMap.levels.push_back(std::move(mirror));
  const Sources src(sourceAt, s);
  for (int c = 0; c < 2 * s.interleave; ++c) {
    Texture2D t;
    t.wrapS = m.wrapS, t.wrapT = m.wrapT;
    const int n = subChainTopSize(s, c), w = m.aspectW * n, h = m.aspectH * n;
    eachLobe(s, out.count, src, c, [&](const LobeSource& box, double e, int k, double rho, double inner) {
      t.levels.push_back(prefilterLobeMap(box, s.lobe, e, m, std::max(w >> k, 1), std::max(h >> k, 1), rho, inner));
    });
    out.subMaps.push_back(std::move(t));
  }
  if (quantise) quantiseChain(out);
  return out;
}

glm::vec3 lobeChainLookup(const LobeChain& c, glm::vec3 dir, float e) {
  const LobeBlend b = lobeBlend(e, float(c.topExponent), c.interleave, c.count, c.wideFrom);
  const glm::vec3 a = b.sub0 < 0 ? c.mirror.sampleLod(dir, 0.0f) : c.sub[size_t(b.sub0)].sampleLod(dir, b.level0);
  const glm::vec3 z = c.sub[size_t(b.sub1)].sampleLod(dir, b.level1);
  return (a + b.t * (z - a)) * c.unscale;
}

}  // namespace shadelab::glossy
