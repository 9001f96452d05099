// `shadelab bench split-sum`: the GGX split sum's error against the full integral, taken apart
// stage by stage over roughness x n.v on each environment (report/benchmarks.h).
#include <omp.h>

#include <cmath>
#include <cstdio>

#include "core/progress.h"
#include "brdf/dfg.h"
#include "brdf/ggx_microfacet.h"
#include "core/diff.h"
#include "core/error.h"
#include "glossy/prefilter.h"
#include "glossy/split_sum.h"
#include "mapping/maps.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "scene/environment.h"

namespace shadelab::report {

namespace {
struct Stage {
  std::string name;
  std::vector<glm::dvec3> values;
};

// Fibonacci directions on the sphere.
glm::dvec3 fibonacci(int i, int n) {
  const double z = 1.0 - 2.0 * (i + 0.5) / n, a = 2.399963229728653 * i, s = std::sqrt(1.0 - z * z);
  return {s * std::cos(a), z, s * std::sin(a)};
}

// A view direction at n.v = nv from n, its azimuth turning with i.
glm::dvec3 viewAt(glm::dvec3 n, double nv, int i) {
  const glm::dvec3 a = std::abs(n.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(n, a)), b = glm::cross(n, t);
  const double phi = 2.0 * conv::kPiD * (0.61803398875 * i - std::floor(0.61803398875 * i));
  return glm::normalize(nv * n + std::sqrt(std::max(1.0 - nv * nv, 0.0)) * (std::cos(phi) * t + std::sin(phi) * b));
}
// The DFG tables measured against the exact DFG: depth and side.
struct Table {
  dfg::Depth depth;
  int size;
};
const Table kTables[] = {{dfg::Depth::Unorm8, 16}, {dfg::Depth::Half, 32}, {dfg::Depth::Half, 128}, {dfg::Depth::Float, 128}};

// One environment as every stage reads it: its texels for the full integral (and upsampled 2x for
// the reference's own error), its --size cube, its chains, the DFG tables and F0.
struct SplitEnv {
  std::string name;
  glossy::TexelField field, fineField;
  CubeTexture box, quadratic, linear, fisChain, phong;
  float e1;  // the Phong chain's level-1 exponent
  std::vector<Texture2D> dfgTables;
  glm::dvec3 f0;
};

// One (roughness, n.v) cell on one environment: every stage against the full integral, and each
// approximation alone against the stage it adds to.
void measureCell(const SplitEnv& e, const SplitSumBenchOptions& o, double r, double nv, BenchDoc& doc) {
  const glm::dvec3 f0 = e.f0;
  const float maxLevel = float(o.levels - 1);
  const double alpha = ggx::alphaFromRoughness(r);
  const int n = o.directions;
  std::vector<glm::dvec3> ref(n), refCheck, refFine;
  std::vector<Stage> stages;
  auto stage = [&](const std::string& s) -> std::vector<glm::dvec3>& {
    for (Stage& x : stages)
      if (x.name == s) return x.values;
    stages.push_back({s, std::vector<glm::dvec3>(n)});
    return stages.back().values;
  };
  const std::string fis = "+ FIS prefilter (" + std::to_string(o.samples) + " samples)";
  const std::string fisChainName = "+ FIS chain (" + std::to_string(o.samples) + " samples), quadratic mip";
  for (const char* s : {"split (exact prefilter, exact DFG)", fis.c_str(), "+ chain (blocks), quadratic mip", fisChainName.c_str(),
                        "+ chain (blocks), linear mip"})
    stage(s);
  for (const Table& t : kTables) stage("+ quadratic chain, DFG " + std::to_string(t.size) + "^2 " + dfg::depthName(t.depth));
  stage("+ quadratic chain, Karis analytic DFG");
  stage("seed Phong chain, e(alpha), x exact DFG");
  stage("seed as shipped: F0 x Phong chain");
  const int checks = std::min(n, 4);
  refCheck.resize(checks), refFine.resize(checks);
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 nn = fibonacci(i, n), v = viewAt(nn, nv, i), rr = glm::reflect(-v, nn);
    const double nvv = std::clamp(glm::dot(nn, v), 0.0, 1.0);
    ref[i] = glossy::ggxFullIntegral(e.field, nn, v, f0, alpha).radiance;
    if (i < checks) refCheck[i] = ref[i], refFine[i] = glossy::ggxFullIntegral(e.fineField, nn, v, f0, alpha, 2).radiance;
    const glm::dvec2 ab = ggx::splitSumDfg(nvv, alpha);
    const glm::dvec3 dfgExact = f0 * ab.x + ab.y;
    const glm::vec3 rf(rr);
    size_t k = 0;
    stages[k++].values[i] = glossy::ggxPrefilterExact(e.field, rr, alpha) * dfgExact;
    stages[k++].values[i] = glossy::ggxPrefilterSampled(e.box, rr, alpha, o.samples) * dfgExact;
    const glm::dvec3 pq(e.quadratic.sampleLod(rf, glossy::lodForRoughness(float(r), glossy::RoughnessMip::Quadratic, maxLevel)));
    stages[k++].values[i] = pq * dfgExact;
    const float lodQ = glossy::lodForRoughness(float(r), glossy::RoughnessMip::Quadratic, maxLevel);
    stages[k++].values[i] = glm::dvec3(e.fisChain.sampleLod(rf, lodQ)) * dfgExact;
    stages[k++].values[i] =
        glm::dvec3(e.linear.sampleLod(rf, glossy::lodForRoughness(float(r), glossy::RoughnessMip::Linear, maxLevel))) * dfgExact;
    for (const Texture2D& t : e.dfgTables) {
      const glm::dvec2 tab(glm::vec2(t.bilinear(0, dfg::tableUv(float(nvv), float(r), t.levels[0].width))));
      stages[k++].values[i] = pq * (f0 * tab.x + tab.y);
    }
    const glm::dvec2 kar(ggx::karisDfgApprox(float(r), float(nvv)));
    stages[k++].values[i] = pq * (f0 * kar.x + kar.y);
    const float ep = float(glossy::phongExponentForAlpha(alpha));
    const glm::dvec3 pp(e.phong.sampleLod(rf, std::min(glossy::lodForExponent(ep, e.e1, maxLevel), maxLevel)));
    stages[k++].values[i] = pp * dfgExact;
    stages[k++].values[i] = pp * f0;
  }
  const DiffStats own = diffValues(std::span<const glm::dvec3>(refCheck), std::span<const glm::dvec3>(refFine));
  for (const Stage& s : stages) {
    const DiffStats d = diffValues(std::span<const glm::dvec3>(s.values), std::span<const glm::dvec3>(ref));
    doc.add("split_sum", {{"env", e.name}, {"roughness", r}, {"nv", nv}, {"case", s.name}, {"pixels", n},
                          {"against", "the full integral over every texel of the source"}, {"rel_rmse", d.relRmse},
                          {"p99_rel", d.p99Rel}, {"max_rel", d.maxRel}, {"ref_pixels", checks}, {"ref_rel_rmse", own.relRmse}});
  }
  // Each approximation alone: a stage against the one it adds to (the split against the
  // reference; FIS and the chains against the exact prefilter at the exact roughness; the
  // tables against the exact DFG on the quadratic chain).
  // (The split itself, stage 0, against the reference is its split_sum row.)
  for (size_t q = 1; q < stages.size(); ++q) {
    const size_t base = q <= 4 ? 0 : q <= 9 ? 2 : stages.size();
    if (base == stages.size()) continue;
    const DiffStats d = diffValues(std::span<const glm::dvec3>(stages[q].values), std::span<const glm::dvec3>(stages[base].values));
    doc.add("split_sum_alone", {{"env", e.name}, {"roughness", r}, {"nv", nv}, {"case", stages[q].name}, {"pixels", n},
                                  {"against", stages[base].name}, {"rel_rmse", d.relRmse}, {"p99_rel", d.p99Rel}});
  }
}

}  // namespace

BenchDoc runSplitSumBench(const SplitSumBenchOptions& o) {
  if (o.directions < 2) throw Error("--directions must be >= 2");
  for (double r : o.roughness)
    if (!(r > 0.0 && r <= 1.0)) throw Error("--roughness: each value must be in (0, 1]");
  for (double nv : o.nv)
    if (!(nv > 0.0 && nv <= 1.0)) throw Error("--nv: each value must be in (0, 1]");
  glossy::GgxChainSpec spec;
  spec.size = o.size, spec.levels = o.levels, spec.samples = o.samples;
  glossy::checkSpec(spec);
  const glossy::ChainSpec phongSpec{o.size, o.levels, glossy::Lobe::Phong, 1.0, true};
  glossy::checkSpec(phongSpec);
  if (o.f0.size() != 3) throw Error("--f0: expected three values");
  const glm::dvec3 f0(o.f0[0], o.f0[1], o.f0[2]);
  BenchDoc doc("split-sum", "glossy environment light: where the split-sum's error comes from");
  doc.settings() = {{"envs", o.envs},   {"roughness", o.roughness}, {"nv", o.nv},     {"directions", o.directions},
                    {"size", o.size},   {"levels", o.levels},       {"samples", o.samples}, {"f0", o.f0}};
  std::vector<Texture2D> dfgTables;
  for (const Table& t : kTables) dfgTables.push_back(dfg::table(t.size, t.depth));
  doc.notef("split sum against the full integral of L f_GGX cos (every texel of the equirect source), F0 = %.2f %.2f %.2f,\n"
            "%d directions per cell (Fibonacci normals, view at n.v), chain %d^2 x %d levels (FIS %d samples), "
            "%d threads; each stage (case) adds one approximation to the one above it",
            f0.x, f0.y, f0.z, o.directions, o.size, o.levels, o.samples, omp_get_max_threads());
  doc.notef("ref_rel_rmse: the reference on the source against itself on the source upsampled 2x with its peak texels cut 2x "
            "finer, over the first %d directions of each cell", std::min(o.directions, 4));
  doc.show("split_sum", "each stage against the full integral",
           {"env", "roughness", "nv", "case", "pixels", "rel_rmse", "p99_rel", "max_rel", "ref_rel_rmse"});
  doc.show("split_sum_alone", "each approximation alone: a stage against the one it adds to",
           {"env", "roughness", "nv", "case", "against", "rel_rmse", "p99_rel"});
  ProgressLine progress("bench split-sum", o.envs.size() * o.roughness.size() * o.nv.size());
  for (const std::string& name : o.envs) {
    const std::string path = mediaFile("world/" + name + ".exr");
    const Environment env = loadEnvironment(path, 0, 0);
    const Image& map = env.map.levels[0];
    SplitEnv e{name, glossy::TexelField::equirect(map), glossy::TexelField::equirect(bilinearUpsample(env.map, 2)), {}, {}, {}, {}, {},
               float(glossy::levelExponent(phongSpec, 1)), dfgTables, f0};
    const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), map, path);
    e.box = CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * o.size, o.size), true);
    glossy::GgxChainSpec linearSpec = spec;
    linearSpec.mip = glossy::RoughnessMip::Linear;
    glossy::GgxChainSpec fisSpec = spec;
    fisSpec.method = glossy::GgxPrefilter::Importance;
    e.quadratic = glossy::prefilterGgx(e.box, spec), e.linear = glossy::prefilterGgx(e.box, linearSpec);
    e.fisChain = glossy::prefilterGgx(e.box, fisSpec);
    e.phong = glossy::prefilterFast(e.box, phongSpec);
    for (double r : o.roughness)
      for (double nv : o.nv) {
        measureCell(e, o, r, nv, doc);
        char what[64];
        std::snprintf(what, sizeof what, "%s r %.2f n.v %.2f", name.c_str(), r, nv);
        progress.step(what);
      }
  }
  progress.finish();
  return doc;
}

}  // namespace shadelab::report