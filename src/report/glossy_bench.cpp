#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "core/progress.h"
#include "core/timing.h"
#include "core/error.h"
#include "brdf/ggx_microfacet.h"
#include "core/diff.h"
#include "glossy/lobe_chain.h"
#include "glossy/prefilter.h"
#include "glossy/split_sum.h"
#include "mapping/maps.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "scene/environment.h"

namespace shadelab::report {

namespace {
// The lookups' directions: one per texel of the seed chain's level 0 (the chain resolves no
// finer), kLookupDirectionsPerSample per --samples (so that the default 200 keeps the 4096
// directions lobe_chain.h's figures were measured with), at most 4096. Each is a brute-force sum
// over the whole source per exponent: 4096 of them at --size 8 took most of a 52 s run.
constexpr int kMaxLookupDirections = 4096, kLookupDirectionsPerSample = 32;
int lookupDirections(const GlossyBenchOptions& o) {
  const long long perTexel = 6LL * o.size * o.size, perSample = 1LL * kLookupDirectionsPerSample * o.samples;
  return int(std::min<long long>({kMaxLookupDirections, perTexel, perSample}));
}

// The accurate chain over the exponents the seed chain spans: up to 4 e_1, where the seed's
// lookups reach its mirror (level 0), at most the technique's e_0, and at least enough for one
// lobe in each sub-chain of both groups (2 m lobes); the wide group from e <= 64 on, as in the
// technique (lobe_chain.h), with m lobes at least in each group. At --size 8 the seed's chain
// ends at e = 64: lobes up to 1024, each on faces fine enough for its width, took 20 s to
// compare with a chain of 510 texels.
constexpr double kWideExponent = 64;

// glossy::bruteForce at several exponents in one pass over the source (each texel's cosine taken
// once): the same sums, without reading the whole source once per exponent.
std::vector<glm::dvec3> bruteForceAt(const glossy::Source& src, glm::dvec3 axis, glossy::Lobe l, const std::vector<double>& es) {
  std::vector<double> cut(es.size()), wsum(es.size(), 0.0);
  std::vector<glm::dvec3> sum(es.size(), glm::dvec3(0.0));
  for (size_t k = 0; k < es.size(); ++k) cut[k] = glossy::lobeCutCos(l, es[k]);
  const double widest = *std::min_element(cut.begin(), cut.end());
  for (size_t i = 0; i < src.dir.size(); ++i) {
    const double c = glm::dot(axis, src.dir[i]);
    if (c <= widest) continue;
    for (size_t k = 0; k < es.size(); ++k) {
      if (c <= cut[k]) continue;
      const double w = glossy::lobeWeight(l, c, es[k]) * src.solidAngle[i];
      sum[k] += w * src.radiance[i];
      wsum[k] += w;
    }
  }
  for (size_t k = 0; k < es.size(); ++k) sum[k] = wsum[k] > 0.0 ? sum[k] / wsum[k] : glm::dvec3(0.0);
  return sum;
}
void spanSeed(glossy::LobeChainSpec& ls, const glossy::ChainSpec& seed) {
  const double fewest = ls.lowExponent * std::pow(4.0, (2.0 * ls.interleave - 1) / ls.interleave) * (1 + 1e-9);
  ls.topExponent = std::min(ls.topExponent, std::max(fewest, 4.0 * glossy::levelExponent(seed, 1)));
  int j = 0;
  while (glossy::lobeExponent(ls, j) > kWideExponent * (1 + 1e-9)) ++j;
  ls.wideFrom = std::clamp(j, ls.interleave, glossy::lobeCount(ls) - ls.interleave);
  glossy::checkSpec(ls);
}
std::string shortNumber(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// The tables as the printer shows them (report/bench_printer.h), in the order they are measured.
void showGlossyTables(BenchDoc& doc, const GlossyBenchOptions& o) {
  doc.show("prefilter", "each chain's prefilter against brute force (extrapolated from sampled texels), median of " +
                            std::to_string(o.runs),
           {"lobe", "method", "ms", "process_cpu_ms", "brute_force_ms", "speedup", "levels_rms_rel_rmse"});
  doc.show("levels", "each level against brute force",
           {"lobe", "method", "level", "exponent", "roughness", "against", "pixels", "rel_rmse", "p99_rel", "max_rel"});
  doc.show("level_choice", "each fast-path setting per level, timed and against brute force on the same texels (--max-error " +
                               shortNumber(o.maxError) + ")",
           {"lobe", "level", "exponent", "pixels", "blocks_per_sigma", "process_cpu_ms", "rel_rmse", "meets_max_error", "chosen",
            "default_setting"});
  doc.show("face_edges", "the faces' border texels against brute force, with the cross-face filter and without",
           {"lobe", "level", "case", "pixels", "rel_rmse"});
  doc.show("memory", "peak memory of the GGX and Phong prefilters against what they hold", {"lobe", "held_mb", "peak_extra_mb", "over_held"});
  doc.show("chains", "the lookups' chains: their size, and the accurate ones' prefilter time",
           {"layout", "chain", "bytes", "lobes", "top_exponent", "ms"});
  doc.show("lookups", "the chains' lookups against brute force over the full-resolution source",
           {"layout", "chain", "exponent", "pixels", "rel_rmse", "p99_rel", "max_rel"});
}
// What every part reads: the options, the source as a map, it resampled into a --size cube, and
// the full-resolution source brute force sums over.
struct GlossyInputs {
  const GlossyBenchOptions& o;
  const mapping::MapImage& src;
  const CubeTexture& box;
  const glossy::Source& full;
};

// The Phong or Gauss chain by the fast path: its time and its levels against brute force (over the
// full-resolution source and over the base cube), each level's settings, and the face edges.
void measureLobeChain(const GlossyInputs& in, glossy::Lobe lobe, BenchDoc& doc) {
  const auto& [o, src, box, full] = in;
  const glossy::ChainSpec s{o.size, o.levels, lobe, 1.0, true};
  glossy::checkSpec(s);
  const char* lobeName = glossy::lobeName(lobe);
  CubeTexture chain;
  const auto [wall, cpu] = medianWallAndCpuMs(o.runs, [&] { chain = glossy::prefilterFast(box, s); });
  const std::vector<glossy::LevelError> errs = glossy::compareWithBrute(chain, full, s, o.samples);
  double bruteMs = 0, se = 0;
  for (const glossy::LevelError& e : errs) {
    bruteMs += 6.0 * (o.size >> e.level) * (o.size >> e.level) * e.bruteSecondsPerTexel * 1e3;
    se += e.relRmse * e.relRmse;  // a summary of the levels' figures (core/diff.h), not another error measure
  }
  const double levelsRms = std::sqrt(se / std::max<size_t>(errs.size(), 1));
  // Against brute force over the base cube itself: the filter's own error, without the
  // resampling of the source into the cube.
  const glossy::Source base = glossy::cubeSource(box, 0);
  for (const glossy::LevelError& e : glossy::compareWithBrute(chain, base, s, std::max(4, o.samples / 4))) {
    doc.add("levels", {{"lobe", lobeName}, {"level", e.level}, {"exponent", e.exponent}, {"pixels", e.samples},
                       {"against", "brute force over the base cube"}, {"rel_rmse", e.relRmse}, {"p99_rel", e.p99Rel},
                       {"max_rel", e.maxRel}});
  }
  doc.add("prefilter", {{"lobe", lobeName}, {"method", "glossy::prefilterFast"}, {"ms", wall}, {"process_cpu_ms", cpu},
                        {"brute_force_ms", bruteMs}, {"extrapolated", true}, {"speedup", bruteMs / wall},
                        {"against", "brute force over the full-resolution source"}, {"levels_rms_rel_rmse", levelsRms}});
  for (const glossy::LevelError& e : errs) {
    doc.add("levels", {{"lobe", lobeName}, {"level", e.level}, {"exponent", e.exponent}, {"pixels", e.samples},
                       {"against", "brute force over the full-resolution source"}, {"rel_rmse", e.relRmse},
                       {"p99_rel", e.p99Rel}, {"max_rel", e.maxRel}});
  }
  // Time against brute-force error per level: every fast-path setting (glossy/prefilter.h).
  const glossy::TunedChain tuned = glossy::prefilterToError(box, full, s, o.maxError, o.samples);
  for (const glossy::LevelChoice& c : tuned.levels)
    for (size_t i = 0; i < c.seconds.size(); ++i)
      doc.add("level_choice", {{"lobe", lobeName}, {"level", c.level}, {"exponent", c.exponent}, {"pixels", c.samples},
                               {"blocks_per_sigma", c.blocksPerSigma[i]}, {"process_cpu_ms", c.seconds[i] * 1e3},
                               {"against", "brute force over the full-resolution source"}, {"rel_rmse", c.relRmse[i]},
                               {"meets_max_error", c.relRmse[i] <= o.maxError}, {"chosen", int(i) == c.chosen},
                               {"default_setting", c.blocksPerSigma[i] == glossy::defaultBlocksPerSigma(c.level)}});
  // Seams: border texels against brute force, with the cross-face filtering and without it.
  glossy::ChainSpec perFace = s;
  perFace.seamFix = false;
  const CubeTexture noFix = glossy::prefilterFast(box, perFace);
  const auto edgeFix = glossy::compareWithBrute(chain, full, s, std::max(4, o.samples / 2), 7, true);
  const auto edgeNoFix = glossy::compareWithBrute(noFix, full, s, std::max(4, o.samples / 2), 7, true);
  for (size_t q = 0; q < edgeFix.size(); ++q) {
    for (const auto& [how, e] : {std::pair{"cross-face filter", edgeFix[q]}, std::pair{"each face alone", edgeNoFix[q]}})
      doc.add("face_edges", {{"lobe", lobeName}, {"level", e.level}, {"case", how}, {"pixels", e.samples},
                             {"against", "brute force over the full-resolution source"}, {"rel_rmse", e.relRmse}});
  }
}

// The GGX split sum's chain of the same size and levels (quadratic mip mapping), by blocks (the
// default) and by FIS, in the same run: their times, and their levels against the exact
// convolution over the base cube (the lab's brute force, timed on the sampled texels and extrapolated).
void measureGgxChain(const GlossyInputs& in, BenchDoc& doc) {
  const auto& [o, src, box, full] = in;
  glossy::GgxChainSpec g;
  g.size = o.size, g.levels = o.levels, g.samples = o.ggxSamples;
  glossy::checkSpec(g);
  glossy::GgxChainSpec gFis = g;
  gFis.method = glossy::GgxPrefilter::Importance;
  // Peak memory first, while nothing else the prefilter makes is held: what it adds at its peak
  // against the bytes it reads (the source cube) and writes (the chain); the Phong chain's beside it.
  CubeTexture chain, fis;
  const double ggxPeak = peakExtraBytes([&] { chain = glossy::prefilterGgx(box, g); });
  const glossy::ChainSpec phongSpec{o.size, o.levels, glossy::Lobe::Phong, 1.0, true};
  size_t phongBytes = 0;
  const double phongPeak = peakExtraBytes([&] { phongBytes = glossy::prefilterFast(box, phongSpec).bytes(); });
  const auto [wall, cpu] = medianWallAndCpuMs(o.runs, [&] { chain = glossy::prefilterGgx(box, g); });
  const auto [fisWall, fisCpu] = medianWallAndCpuMs(o.runs, [&] { fis = glossy::prefilterGgx(box, gFis); });
  const glossy::TexelField base = glossy::TexelField::cube(box, 0);
  double bruteMs = 0;
  constexpr double kMiB = 1048576.0;
  const double sourceMb = box.bytes() / kMiB, ggxMb = chain.bytes() / kMiB, phongMb = phongBytes / kMiB;
  for (const auto& [lobe, peak, mb] : {std::tuple{"ggx", ggxPeak, ggxMb}, std::tuple{"phong", phongPeak, phongMb}})
    if (peak >= 0)
      doc.add("memory", {{"lobe", lobe}, {"held_mb", sourceMb + mb}, {"peak_extra_mb", peak / kMiB},
                         {"over_held", (sourceMb + peak / kMiB) / (sourceMb + mb)}});
  for (int k = 1; k < g.levels; ++k) {
    const int n = o.size >> k, count = std::min(o.samples, 6 * n * n);
    const double alpha = ggx::alphaFromRoughness(glossy::roughnessForLevel(k, g.mip, g.levels));
    std::vector<glm::vec3> got(count), gotFis(count);
    std::vector<glm::dvec3> want(count);
    std::vector<glm::vec3> dirs(count);
    for (int q = 0; q < count; ++q) {
      const int t = int((q * 7919LL) % (6LL * n * n)), f = t / (n * n), j = (t % (n * n)) / n, i = t % n;
      dirs[q] = glm::vec3(glossy::texelDir(f, i, j, n));
      got[q] = chain.faces[f].levels[k].at(i, j);
      gotFis[q] = fis.faces[f].levels[k].at(i, j);
    }
    const auto [ms, cpuMs] = medianWallAndCpuMs(1, [&] {
#pragma omp parallel for schedule(dynamic, 1)
      for (int q = 0; q < count; ++q) want[q] = glossy::ggxPrefilterExact(base, glm::dvec3(dirs[q]), alpha);
    });
    (void)cpuMs;
    bruteMs += ms / count * 6.0 * n * n;
    const DiffStats d = diffValues(std::span<const glm::vec3>(got), std::span<const glm::dvec3>(want));
    const DiffStats dFis = diffValues(std::span<const glm::vec3>(gotFis), std::span<const glm::dvec3>(want));
    for (const auto& [method, e] : {std::pair{"blocks", d}, std::pair{"importance", dFis}})
      doc.add("levels", {{"lobe", "ggx"}, {"method", method}, {"level", k}, {"roughness", glossy::roughnessForLevel(k, g.mip, g.levels)},
                         {"pixels", count}, {"against", "the exact GGX convolution over the base cube"},
                         {"rel_rmse", e.relRmse}, {"p99_rel", e.p99Rel}, {"max_rel", e.maxRel}});
  }
  doc.add("prefilter", {{"lobe", "ggx"}, {"method", "glossy::prefilterGgx (blocks)"}, {"ms", wall}, {"process_cpu_ms", cpu},
                        {"brute_force_ms", bruteMs}, {"extrapolated", true}, {"speedup", bruteMs / wall},
                        {"against", "the exact GGX convolution over the base cube"}});
  doc.add("prefilter", {{"lobe", "ggx"}, {"method", "glossy::prefilterGgx (FIS)"}, {"ms", fisWall}, {"process_cpu_ms", fisCpu},
                        {"brute_force_ms", bruteMs}, {"extrapolated", true}, {"speedup", bruteMs / fisWall},
                        {"against", "the exact GGX convolution over the base cube"}});
}

// The looked-up radiance (what glossy-cube and glossy-map shade with) of the seed's chains and
// the accurate ones against brute force over the full source, Phong, at directions spread
// evenly over the sphere (a Fibonacci lattice: as a mirror sphere's pixels spread them).
void measureLookups(const GlossyInputs& in, BenchDoc& doc) {
  const auto& [o, src, box, full] = in;
  struct Chain {
    std::string name;  // cube, equirect, paraboloid
    const mapping::MapSpec* map = nullptr;
    CubeTexture seedCube;
    Texture2D seedMap;
    glossy::LobeChain accurate;
    double accurateMs = 0;
    size_t seedBytes() const { return map ? seedMap.bytes() : seedCube.bytes(); }
  };
  const glossy::ChainSpec seed{o.size, o.levels, glossy::Lobe::Phong, 1.0, true};
  const auto sourceAt = [&](int n) { return CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * n, n), false); };
  std::vector<Chain> chains(3);
  for (size_t k = 0; k < chains.size(); ++k) {
    Chain& c = chains[k];
    c.name = k == 0 ? "cube" : k == 1 ? "equirect" : "paraboloid";
    if (k == 0) {
      glossy::LobeChainSpec ls;
      ls.size = o.size;
      spanSeed(ls, seed);
      c.seedCube = glossy::prefilterFast(box, seed);
      c.accurateMs = medianWallAndCpuMs(1, [&] { c.accurate = glossy::prefilterLobeChain(sourceAt, box, ls); }).wallMs;
      continue;
    }
    c.map = &mapping::findMap(c.name);
    const mapping::MapSpec& m = *c.map;
    const auto level0 = [&] { return mapping::resample(src, m, m.aspectW * o.size, m.aspectH * o.size); };
    c.seedMap = glossy::prefilterMap(box, seed, m, level0());
    glossy::LobeChainSpec ls = glossy::mapLobeChainSpec(m, o.size);
    spanSeed(ls, seed);
    c.accurateMs = medianWallAndCpuMs(1, [&] { c.accurate = glossy::prefilterLobeMapChain(sourceAt, level0(), ls); }).wallMs;
  }
  const int kDirections = lookupDirections(o);
  std::vector<glm::vec3> dirs(kDirections);
  for (int q = 0; q < kDirections; ++q) {
    const float z = 1.0f - (q + 0.5f) * 2.0f / kDirections, r = std::sqrt(1.0f - z * z), phi = 2.39996323f * q;
    dirs[q] = {r * std::cos(phi), z, r * std::sin(phi)};
  }
  doc.notef("chain lookups: Phong, %d directions over the sphere; seed chains %d^2 x %d levels RGBA32F, accurate ones "
            "RGB9_E5 with lobes e = %g down to 1 (cube: bilinear, maps: Catmull-Rom)", kDirections, o.size, o.levels,
            chains[0].accurate.topExponent);
  for (const Chain& c : chains) {
    doc.add("chains", {{"layout", c.name}, {"chain", "seed"}, {"bytes", double(c.seedBytes())}, {"lobes", o.levels - 1}});
    doc.add("chains", {{"layout", c.name}, {"chain", "accurate"}, {"bytes", double(c.accurate.bytes())}, {"lobes", c.accurate.count},
                        {"top_exponent", c.accurate.topExponent}, {"ms", c.accurateMs}});
  }
  const std::vector<double> exponents{1.0, 8.0, 64.0, 512.0, 1000.0};
  std::vector<std::vector<glm::dvec3>> wantAt(kDirections);
#pragma omp parallel for schedule(dynamic, 8)
  for (int q = 0; q < kDirections; ++q) wantAt[q] = bruteForceAt(full, glm::dvec3(dirs[q]), glossy::Lobe::Phong, exponents);
  for (size_t k = 0; k < exponents.size(); ++k) {
    const double e = exponents[k];
    std::vector<glm::dvec3> want(kDirections);
    for (int q = 0; q < kDirections; ++q) want[q] = wantAt[q][k];
    const float lod = glossy::lodForExponent(float(e), float(glossy::levelExponent(seed, 1)), float(o.levels - 1));
    for (const Chain& c : chains) {
      std::vector<glm::vec3> gotSeed(kDirections), gotAccurate(kDirections);
      for (int q = 0; q < kDirections; ++q) {
        gotSeed[q] = c.map ? c.seedMap.sampleLod(c.map->dirToUv(dirs[q]), lod) : c.seedCube.sampleLod(dirs[q], lod);
        gotAccurate[q] = c.map ? glossy::lobeMapLookup(c.accurate, *c.map, dirs[q], float(e)) : glossy::lobeChainLookup(c.accurate, dirs[q], float(e));
      }
      const DiffStats a = diffValues(std::span<const glm::vec3>(gotSeed), std::span<const glm::dvec3>(want));
      const DiffStats b = diffValues(std::span<const glm::vec3>(gotAccurate), std::span<const glm::dvec3>(want));
      for (const auto& [name, d] : {std::pair{"seed", a}, std::pair{"accurate", b}})
        doc.add("lookups", {{"layout", c.name}, {"chain", name}, {"exponent", e}, {"pixels", kDirections},
                            {"against", "brute force over the full-resolution source"},
                            {"rel_rmse", d.relRmse}, {"p99_rel", d.p99Rel}, {"max_rel", d.maxRel}});
    }
  }
}

}  // namespace

BenchDoc runGlossyBench(const GlossyBenchOptions& o) {
  if (o.samples < 4 || o.runs < 1) throw Error("--samples must be >= 4 and --runs >= 1");
  // Before any work or output: the chains all have these levels.
  if (const std::string why = glossy::chainLevelsProblem(o.levels, o.size); !why.empty())
    throw Error("--levels " + std::to_string(o.levels) + " with --size " + std::to_string(o.size) + ": " + why);
  const Environment env = loadEnvironment(o.env, 0, 0);
  const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), env.map.levels[0], o.env);
  const CubeTexture box = CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * o.size, o.size), true);
  const glossy::Source full = glossy::equirectSource(env.map.levels[0]);
  BenchDoc doc("glossy", "how fast the glossy prefilter's fast path is and how far each level is from brute force");
  doc.settings() = {{"size", o.size}, {"levels", o.levels}, {"samples", o.samples}, {"runs", o.runs},
                    {"max_error", o.maxError}, {"env", o.env}};
  doc.notef("%s (%dx%d), %d^2 cube, %d levels, %d threads, brute force sampled at %d texels per level", o.env.c_str(),
            env.map.width(), env.map.height(), o.size, o.levels, omp_get_max_threads(), o.samples);
  showGlossyTables(doc, o);
  ProgressLine progress("bench glossy", 4);  // the Phong chain, the Gauss chain, the GGX chain, the lookups
  const GlossyInputs in{o, src, box, full};
  for (glossy::Lobe lobe : {glossy::Lobe::Phong, glossy::Lobe::Gauss}) {
    measureLobeChain(in, lobe, doc);
    progress.step(std::string(glossy::lobeName(lobe)) + " chain");
  }
  measureGgxChain(in, doc);
  progress.step("ggx chain");
  measureLookups(in, doc);
  progress.step("chain lookups");
  progress.finish();
  return doc;
}

}  // namespace shadelab::report
