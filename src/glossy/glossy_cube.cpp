// Glossy reflection from a prefiltered cube chain. GLSL twin: glsl/glossy/glossy_cube.glsl.
#include <memory>

#include "glossy/glossy_reference.h"
#include "glossy/lobe_chain.h"
#include "glossy/lobe_uniforms.h"
#include "glossy/prefilter.h"
#include "mapping/maps.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::glossy_cube {

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps" (the seed's glossy
// reflections from prefiltered environment maps).
extern const char* const kFormula = "L = F0 * L_k(r), L_k(r) = int L_env(l) D_k(r.l) dl / int D_k(r.l) dl; D = (r.l)^e (Phong) or exp(-theta^2 e / 2) (Gauss); mip k = 1 + 0.5 log2(e_1 / e)";

bool accurate(const ParamValues& p) { return p.choice("chain") == "accurate"; }

glossy::LobeChainSpec lobeSpec(const ParamValues& p) {
  glossy::LobeChainSpec s = glossy::lobeChainSpec(p);
  s.seamFix = p.flag("seam_fix");
  return s;
}

glossy::ChainSpec chainSpec(const ParamValues& p) {
  glossy::ChainSpec s;
  s.size = p.integer("size");
  s.levels = glossy::chainLevels(p);
  s.lobe = glossy::parseLobe(p.choice("lobe"));
  s.topExponent = p.real("top_exponent");
  s.seamFix = p.flag("seam_fix");
  return s;
}

// The `sampling` choice: the plain box mip chain rather than the prefiltered one.
bool boxMip(const ParamValues& p) { return p.choiceAs<bool>("sampling", {{"prefiltered", false}, {"box-mip", true}}); }

// The box chain's level with the lobe's blur: a box of width w has the standard deviation
// w / sqrt(12), so it matches sigma log2(sqrt(12)) levels above the prefiltered chain's level.
// The shader gets it as u_boxLodOffset.
constexpr float kBoxLodOffset = 1.7925f;

// The environment resampled into a cube of the base size, then prefiltered (prefilter.h), or
// its plain box mip chain (sampling = box-mip: the seed's "artifacts from
// sampling cube map"). Done in-process; `shadelab prefilter` writes the same chain to files.
// The accurate chain's lobes are a shared part: the sizes that give the same sources (64 to 256
// at the defaults) give the same lobes, and differ only in the mirror.
Precomputed precomputeShared(const Environment& env, const ParamValues& p, const PrecomputeParts& parts) {
  const mapping::MapSpec& eq = mapping::findMap("equirect");
  const mapping::MapSpec& cb = mapping::findMap("cube");
  const auto resampled = [&](int n, bool mipmapped) {
    const mapping::MapImage src = mapping::viewMapImage(eq, env.map, env.path);
    return CubeTexture::fromFaceList(mapping::resample(src, cb, 6 * n, n), mipmapped);
  };
  // The other chain's samplers get a black texel: every sampler the shader declares is bound.
  const auto none = [] { return CubeTexture::fromFaceList(Image(6, 1), false); };
  Precomputed out;
  out.floats["u_boxLodOffset"] = kBoxLodOffset;
  if (accurate(p)) {
    const glossy::LobeChainSpec s = lobeSpec(p);
    glossy::checkSpec(s);
    const auto lobeName = [](int k) { return "lobes" + std::to_string(k); };
    // A kept part holds every sub-chain at its face side (a store refuses one that does not).
    const auto lobesProblem = [&](const Precomputed& l) -> std::string {
      for (int k = 0; k < 2 * s.interleave; ++k) {
        const auto c = l.cubes.find(lobeName(k));
        if (c == l.cubes.end()) return "the glossy lobes lack cube " + lobeName(k);
        if (c->second.size() != glossy::subChainTopSize(s, k)) return "the glossy lobes' cube " + lobeName(k) + " is not of its face side";
      }
      return "";
    };
    Precomputed lobes = parts(glossy::lobesKey(s), [&] {
      Precomputed l;
      std::vector<CubeTexture> sub = glossy::prefilterLobes([&](int n) { return resampled(n, false); }, s);
      for (size_t k = 0; k < sub.size(); ++k) l.cubes[lobeName(int(k))] = std::move(sub[k]);
      return l;
    }, lobesProblem);
    std::vector<CubeTexture> sub;
    for (int k = 0; k < 2 * s.interleave; ++k) sub.push_back(std::move(lobes.cubes.at(lobeName(k))));
    glossy::LobeChain c = glossy::assembleLobeChain(resampled(s.size, false), std::move(sub), s);
    glossy::putLobeFloats(c, out);
    out.cubes["u_mirror"] = std::move(c.mirror);
    for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) out.cubes["u_lobes" + std::to_string(k)] = std::move(c.sub[size_t(k)]);
    out.floats["u_levelOneExponent"] = 1.0f, out.floats["u_chainMaxLevel"] = 0.0f;
    out.cubes["u_seedChain"] = none();
    return out;
  }
  const glossy::ChainSpec s = chainSpec(p);
  glossy::checkSpec(s);
  CubeTexture box = resampled(s.size, true);  // the resampling source is freed before the chain is made
  out.floats["u_levelOneExponent"] = float(glossy::levelExponent(s, 1));
  if (boxMip(p)) {
    out.floats["u_chainMaxLevel"] = float(box.maxLevel());
    out.cubes["u_seedChain"] = std::move(box);
  } else {
    out.floats["u_chainMaxLevel"] = float(s.levels - 1);
    out.cubes["u_seedChain"] = glossy::prefilterFast(box, s);
  }
  glossy::putUnusedLobeFloats(out);
  out.cubes["u_mirror"] = none();
  for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) out.cubes["u_lobes" + std::to_string(k)] = none();
  return out;
}

// Without a store: each part made on the spot.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeShared(env, p, [](const std::string&, const std::function<Precomputed()>& make, const PartCheck&) { return make(); });
}

// What precompute reads: each chain its own parameters.
std::vector<std::string> precomputeReads(const ParamValues& p) {
  if (accurate(p)) return {"chain", "lobe", "size", "texels_per_sigma", "seam_fix"};
  return {"chain", "lobe", "size", "levels", "top_exponent", "seam_fix", "sampling"};
}

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; lod mapping in prefilter.h.
glm::vec3 glossyCube(const CubeTexture& chain, const Environment& env, const Surface& s, float e, float e1, float maxLevel, bool box) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  const float lod = glossy::lodForExponent(e, e1, maxLevel) + (box ? kBoxLodOffset : 0.0f);
  return chain.sampleLod(env.envFromWorld * r, std::min(lod, maxLevel));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const float e = in.params.real("exponent");
  if (accurate(in.params)) {
    auto c = std::make_shared<glossy::LobeChain>(glossy::lobeChainOf(in.pre));
    c->mirror = in.pre.cube("u_mirror");
    for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) c->sub.push_back(in.pre.cube("u_lobes" + std::to_string(k)));
    const glm::mat3 envFromWorld = in.env.envFromWorld;
    return [=](const Surface& s) { return f0 * glossy::lobeChainLookup(*c, envFromWorld * glm::reflect(-s.view, s.normal), e); };
  }
  const float e1 = in.pre.real("u_levelOneExponent"), maxLevel = in.pre.real("u_chainMaxLevel");
  const bool box = boxMip(in.params);
  const CubeTexture* chain = &in.pre.cube("u_seedChain");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * glossyCube(*chain, *env, s, e, e1, maxLevel, box); };
}

// The exact value (glossy_reference.h).
CpuShader reference(const ShadeInputs& in) { return glossy::glossyReference(in, chainSpec(in.params).lobe); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "glossy-cube",
      .family = "glossy",
      .question = kGlossyQuestion,
      .summary = "Glossy reflection from a cube chain prefiltered with Phong or Gaussian lobes (brute-force reference)",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = concat({glossyLobeParams(),
                         {P::choice("chain", {"accurate", "seed"}, 0, "accurate: lobes 4^(1/4) apart in exponent (1 to 1024), each with enough texels across its width, RGB9_E5 (lobe_chain.h); seed: one lobe a mip level, 4x apart").sweeping({1})},
                         glossyChainParams("face side of level 0, the mirror (accurate chain: the mirror alone, read for e above 1024; its lobes' faces follow texels_per_sigma)"),
                         {P::real("texels_per_sigma", 3.1f, 0.5, 6, "texels", "accurate chain: texels across each sharp lobe's width sigma = 1/sqrt(e) at a face centre (lobes e <= 64: 6)"),
                          P::flag("seam_fix", true, "filter across cube faces (false: each face alone, seams)"),
                          P::choice("sampling", {"prefiltered", "box-mip"}, 0, "seed chain: prefiltered lobe chain, or the plain box mip chain at the level of equal blur (blocky, seams: the seed's cube-map sampling artifacts)").sweepingWith({1}, "chain", 1)}}),
      .precompute = precompute,
      .precomputeShared = precomputeShared,
      .glsl = "glossy/glossy_cube.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference,
      .precomputeReads = precomputeReads};
}

}  // namespace shadelab::twin::glossy_cube
