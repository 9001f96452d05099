// GGX environment light by the split sum. GLSL twin: glsl/glossy/ggx_split_sum.glsl.
#include <functional>
#include <memory>
#include <string>

#include "brdf/dfg.h"
#include "brdf/ggx_microfacet.h"
#include "glossy/ggx_full_integral.h"
#include "glossy/split_sum.h"
#include "mapping/maps.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ggx_split_sum {

// Karis 2013, "Real Shading in Unreal Engine 4"; multiple scattering: Fdez-Aguera 2019.
extern const char* const kFormula =
    "L = P(r, roughness) (F0 A + B) [+ FmsEms E(n) / pi], P = int L D (r.l) dl / int D (r.l) dl from the chain at "
    "lod(roughness), (A, B) = DFG(n.v, roughness)";

glossy::GgxChainSpec chainSpec(const ParamValues& p) {
  glossy::GgxChainSpec s;
  s.size = p.integer("size");
  s.levels = p.integer("levels");
  s.mip = p.choiceAs<glossy::RoughnessMip>("mip_mapping", {{"linear", glossy::RoughnessMip::Linear},
                                                             {"quadratic", glossy::RoughnessMip::Quadratic}});
  s.method = p.choiceAs<glossy::GgxPrefilter>("prefilter", {{"blocks", glossy::GgxPrefilter::Blocks},
                                                            {"importance", glossy::GgxPrefilter::Importance},
                                                            {"exact", glossy::GgxPrefilter::Exact}});
  if (s.method == glossy::GgxPrefilter::Importance) s.samples = p.integer("samples");
  return s;
}

// What precompute reads: the chain's parameters (samples only for importance sampling) and the
// DFG table's.
std::vector<std::string> precomputeReads(const ParamValues& p) {
  std::vector<std::string> names = {"prefilter", "mip_mapping", "size", "levels", "dfg_size", "dfg_depth"};
  if (p.choice("prefilter") == "importance") names.push_back("samples");
  return names;
}

dfg::Depth depthOf(const ParamValues& p) { return dfg::parseDepth(p.choice("dfg_depth")); }

// The environment resampled into a mip-mapped cube of the base size, its GGX chain (split_sum.h),
// the DFG table at its size and depth, and the order-3 SH irradiance (R&H 2001's matrix) that
// lights the multiple-scattering term. None of it depends on roughness, F0 or the flags the
// shader reads, so the roughness slider moves along the chain without precomputing again. The
// chain is a shared part: the DFG table's sizes and depths use the same one.
Precomputed precomputeShared(const Environment& env, const ParamValues& p, const PrecomputeParts& parts) {
  const glossy::GgxChainSpec s = chainSpec(p);
  glossy::checkSpec(s);
  std::string chainKey = "chain size=" + std::to_string(s.size) + " levels=" + std::to_string(s.levels) +
                         " mip=" + std::to_string(int(s.mip)) + " method=" + std::to_string(int(s.method));
  if (s.method == glossy::GgxPrefilter::Importance) chainKey += " samples=" + std::to_string(s.samples);
  Precomputed out = parts(chainKey, [&] {
    CubeTexture box = [&] {
      const mapping::MapImage src = mapping::viewMapImage(mapping::findMap("equirect"), env.map, env.path);
      return CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * s.size, s.size), true);
    }();
    Precomputed chain;
    chain.cubes["u_chain"] = glossy::prefilterGgx(box, s);
    return chain;
  }, [&](const Precomputed& part) -> std::string {
    // A kept part holds the chain at its face side and levels (a store refuses one that does not).
    const auto c = part.cubes.find("u_chain");
    if (c == part.cubes.end()) return "the GGX chain part lacks its cube";
    if (c->second.size() != s.size || c->second.maxLevel() != s.levels - 1) return "the GGX chain is not of its face side and levels";
    return "";
  });
  out.floats["u_chainMaxLevel"] = float(s.levels - 1);
  out.textures["u_dfgTable"] = dfg::table(p.integer("dfg_size"), depthOf(p));
  out.vec3Arrays["u_rhM"] = sh::rhMatrix(sh::project(env.map.levels[0], 3, glm::transpose(env.envFromWorld)));
  return out;
}

// Without a store: the chain made on the spot.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeShared(env, p, [](const std::string&, const std::function<Precomputed()>& make, const PartCheck&) { return make(); });
}

glm::vec2 splitSumDfgLookup(const Texture2D& table, bool analytic, float nv, float roughness) {
  if (analytic) return ggx::karisDfgApprox(roughness, nv);
  return glm::vec2(table.bilinear(0, dfg::tableUv(nv, roughness, table.levels[0].width)));
}

struct Inputs {
  const CubeTexture* chain;
  const Texture2D* table;
  const std::vector<glm::vec3>* rhM;
  glm::mat3 envFromWorld;
  float maxLevel;
  glossy::RoughnessMip mip;
  bool analytic;
};

glm::vec3 ggxSplitSum(const Inputs& in, const Surface& s, float roughness, glm::vec3 f0, bool multiscatter) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  const float nv = std::clamp(glm::dot(s.normal, s.view), 0.0f, 1.0f);
  const glm::vec3 prefiltered = in.chain->sampleLod(in.envFromWorld * r, glossy::lodForRoughness(roughness, in.mip, in.maxLevel));
  const glm::vec2 ab = splitSumDfgLookup(*in.table, in.analytic, nv, roughness);
  glm::vec3 l = prefiltered * (f0 * ab.x + glm::vec3(ab.y));
  if (multiscatter) {
    const glm::vec3 e = glm::max(sh::rhIrradiance(*in.rhM, sh::toShAxes(s.normal)), glm::vec3(0.0f));
    l += ggx::multiscatterWeight(f0, ab.x, ab.y) * e / conv::kPi;
  }
  return l;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Inputs inputs{&in.pre.cube("u_chain"), &in.pre.texture("u_dfgTable"), &in.pre.vec3Array("u_rhM"), in.env.envFromWorld,
                      in.pre.real("u_chainMaxLevel"), chainSpec(in.params).mip,
                      in.params.choiceAs<bool>("dfg", {{"table", false}, {"karis", true}})};
  const float roughness = in.params.real("roughness");
  const glm::vec3 f0 = in.params.vec("f0");
  const bool multiscatter = in.params.flag("multiscatter");
  return [=](const Surface& s) { return ggxSplitSum(inputs, s, roughness, f0, multiscatter); };
}

// Not split: the per-pixel integral of L f_GGX (n.l) over every texel of the equirect source
// (glossy::GgxFullIntegralTree, whose slow check is glossy::ggxFullIntegral; texels the kernel
// varies across are cut into sub-texels), with the
// multiple-scattering term FmsEms E / pi from (A, B) at the pixel's n.v (glossy::DfgOverNv) and the exact irradiance (the model the technique approximates, without its table, chain or
// SH). The source is the map's bilinear function (as the technique reads it; TexelField's
// Bilinear): quality q sums it on a sqrt(q) x finer grid of texels, its peak texels cut sqrt(q) x
// finer, so that q 1 and q 4 integrate one function and their difference is q 1's error.
CpuShader reference(const ShadeInputs& in) {
  // A map of fewer than kReferenceRows rows is summed on a grid of at least as many: on texels
  // wider than that, a broad lobe's centre sums and the horizon's cut were 0.1-2% off on an 8 x 4
  // map, and its quality-4 check moved with them.
  constexpr int kReferenceRows = 256;
  const int up = referenceUpsampling(in.referenceQuality);
  const int rows = std::max(1, (kReferenceRows + in.env.map.height() - 1) / in.env.map.height());
  auto tree = std::make_shared<const glossy::GgxFullIntegralTree>(
      glossy::TexelField::equirect(in.env.map.levels[0], glossy::Reconstruction::Bilinear, up * rows));
  const double alpha = ggx::alphaFromRoughness(double(in.params.real("roughness")));
  const glm::dvec3 f0 = glm::dvec3(in.params.vec("f0"));
  const bool multiscatter = in.params.flag("multiscatter");
  const glm::dmat3 envFromWorld = glm::dmat3(in.env.envFromWorld);
  // (A, B) at the pixel's n.v: ggx::splitSumDfg is under 1e-5 off its k = 512 value at k = 48
  // from n.v = 0.002 (tests/test_split_sum.cpp), far under the reference's own error; its k^2
  // cosines were a quarter of a pixel's cost at k = 96, a fifth at 48, so it is tabulated over
  // n.v once (glossy::DfgOverNv, within 1.1e-6 of the rule).
  constexpr int kDfgNodes = 48;
  const auto dfg = multiscatter ? std::make_shared<const glossy::DfgOverNv>(alpha, kDfgNodes) : nullptr;
  return [=](const Surface& s) {
    const glm::dvec3 n = glm::normalize(envFromWorld * glm::dvec3(s.normal)), v = glm::normalize(envFromWorld * glm::dvec3(s.view));
    const glossy::FullIntegral full = (*tree)(n, v, f0, alpha, up);
    glm::dvec3 l = full.radiance;
    if (multiscatter) {
      const glm::dvec2 ab = (*dfg)(glm::dot(n, v));
      l += ggx::multiscatterWeight(f0, ab.x, ab.y) * full.irradiance / conv::kPiD;
    }
    return glm::vec3(l);
  };
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ggx-split-sum",
      .family = "glossy",
      .question = kSplitSumQuestion,
      .summary = "GGX environment light by the split sum (Karis 2013): a GGX chain and a DFG table, multiple scattering optional",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::real("roughness", 0.4f, 0.02, 1, "", "perceptual roughness r (alpha = r^2); moves along the chain: lod = L r or L r (2 - r)")
                     .sweepingMaterial({0.1f, 0.7f}).shading(),
                 P::color("f0", {0.95f, 0.93f, 0.88f}, 0, 1, "", "Schlick's F0 per channel (silver)").shading(),
                 P::flag("multiscatter", true, "energy compensation for multiple scattering (Fdez-Aguera 2019), lit by the SH9 irradiance").shading(),
                 P::choice("prefilter", {"blocks", "importance", "exact"}, 0, "the kernel D (r.l) at n = v = r summed over blocks of the base cube, fine near r and coarser on its tail; GGX importance sampling with filtered importance sampling (Krivanek & Colbert 2008, as cmgen); or the exact convolution over every texel of the base cube")
                     .sweepingWith({2}, "size", 32),  // every texel against every texel: 1/256 of the cost at 128
                 P::integer("samples", 64, 1, 4096, "", "importance sampling: samples per texel").sweepingWith({16, 64, 256}, "prefilter", 1),
                 P::choice("mip_mapping", {"linear", "quadratic"}, 1, "roughness to mip level: linear L r (glTF-IBL-Sampler) or quadratic L r (2 - r) (filament)").sweeping({0}),
                 P::integer("size", 128, 8, 1024, "texels", "face side of level 0 (the mirror)").sweeping({64, 256}),
                 P::integer("levels", 6, 2, 11, "", "levels of the chain, at most log2(size) + 1; level k holds roughness lod^-1(k)"),
                 P::choice("dfg", {"table", "karis"}, 0, "the lab's DFG table, or Karis's analytic fit (2014, mobile)").sweeping({1}).shading(),
                 P::integer("dfg_size", 32, 16, 128, "texels", "side of the DFG table (three.js 32, filament 128)").sweeping({16, 128}),
                 P::choice("dfg_depth", {"8-bit", "half", "float"}, 1, "storage of the DFG table (glTF-IBL-Sampler 8-bit, filament and three.js half)").sweeping({0, 2})},
      .precompute = precompute,
      .precomputeShared = precomputeShared,
      .glsl = "glossy/ggx_split_sum.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,  // a trilinear lookup in the chain, a bilinear one in the DFG table
      .reference = reference,
      .precomputeReads = precomputeReads};
}

}  // namespace shadelab::twin::ggx_split_sum
