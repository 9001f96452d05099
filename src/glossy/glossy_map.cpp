// Glossy reflection from a prefiltered lat-long or dual-paraboloid chain (to compare with the
// cube's). GLSL twin: glsl/glossy/glossy_map.glsl.
#include <memory>

#include "glossy/glossy_reference.h"
#include "glossy/lobe_chain.h"
#include "glossy/lobe_uniforms.h"
#include "glossy/prefilter.h"
#include "mapping/maps.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::glossy_map {

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; maps: Blinn & Newell
// 1976 (lat-long), Heidrich & Seidel 1998 (dual paraboloid).
extern const char* const kFormula = "L = F0 * L_k(uv(r)), L_k(r) = int L_env(l) D_k(r.l) dl / int D_k(r.l) dl; D = (r.l)^e (Phong) or exp(-theta^2 e / 2) (Gauss); mip k = 1 + 0.5 log2(e_1 / e)";

const std::string& mapName(const ParamValues& p) { return p.choice("map"); }  // a mapping::allMaps() name

bool accurate(const ParamValues& p) { return p.choice("chain") == "accurate"; }

// The `accurate` chain: glossy-cube's lobes (lobe_chain.h) in the map's layout.
glossy::LobeChainSpec lobeSpec(const ParamValues& p) {
  glossy::LobeChainSpec s = glossy::lobeChainSpec(p);
  s.wideTexelsPerSigma = glossy::kMapWideTexelsPerSigma;
  s.map = &mapping::findMap(mapName(p));
  return s;
}

// Level 0: the environment resampled into the map; the seed's levels >= 1 filtered from a cube of
// the base size (prefilter.h), texel by texel in the map's own layout; the accurate chain's lobes
// from the cubes lobe_chain.h asks for.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  const mapping::MapSpec& to = mapping::findMap(mapName(p));
  const mapping::MapImage src = mapping::viewMapImage(mapping::findMap("equirect"), env.map, env.path);
  const auto cubeOf = [&](int n) { return CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * n, n), false); };
  const int size = p.integer("size");
  // The other chain's samplers get a black texel: every sampler the shader declares is bound.
  const auto none = [] { return Texture2D::fromImage(Image(1, 1), Wrap::ClampToEdge, Wrap::ClampToEdge, false); };
  Precomputed out;
  if (accurate(p)) {
    const glossy::LobeChainSpec s = lobeSpec(p);
    glossy::checkSpec(s);
    glossy::LobeChain c = glossy::prefilterLobeMapChain(cubeOf, mapping::resample(src, to, to.aspectW * size, to.aspectH * size), s);
    glossy::putLobeFloats(c, out);
    std::vector<glm::vec3> sizes{{c.mirrorMap.width(), c.mirrorMap.height(), 0}};
    for (const Texture2D& t : c.subMaps) sizes.push_back({t.width(), t.height(), 0});
    out.vec3Arrays["u_lobeMapSizes"] = sizes;
    out.textures["u_mirrorMap"] = std::move(c.mirrorMap);
    for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) out.textures["u_lobeMaps" + std::to_string(k)] = std::move(c.subMaps[size_t(k)]);
    out.floats["u_levelOneExponent"] = 1.0f, out.floats["u_chainMaxLevel"] = 0.0f;
    out.textures["u_seedChain"] = none();
    return out;
  }
  glossy::ChainSpec s;
  s.size = size;
  s.levels = glossy::chainLevels(p);
  s.lobe = glossy::parseLobe(p.choice("lobe"));
  s.topExponent = p.real("top_exponent");
  glossy::checkSpec(s);
  out.textures["u_seedChain"] = glossy::prefilterMap(cubeOf(s.size), s, to, mapping::resample(src, to, to.aspectW * s.size, to.aspectH * s.size));
  out.floats["u_levelOneExponent"] = float(glossy::levelExponent(s, 1));
  out.floats["u_chainMaxLevel"] = float(s.levels - 1);
  glossy::putUnusedLobeFloats(out);
  out.vec3Arrays["u_lobeMapSizes"] = std::vector<glm::vec3>(9, glm::vec3(1, 1, 0));
  out.textures["u_mirrorMap"] = none();
  for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) out.textures["u_lobeMaps" + std::to_string(k)] = none();
  return out;
}

// What precompute reads: each chain its own parameters.
std::vector<std::string> precomputeReads(const ParamValues& p) {
  if (accurate(p)) return {"chain", "map", "lobe", "size", "texels_per_sigma"};
  return {"chain", "map", "lobe", "size", "levels", "top_exponent"};
}

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; lod mapping in prefilter.h.
glm::vec3 glossyMap(const Texture2D& chain, const mapping::MapSpec& map, const Environment& env, const Surface& s, float e, float e1, float maxLevel) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  return chain.sampleLod(map.dirToUv(env.envFromWorld * r), glossy::lodForExponent(e, e1, maxLevel));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const float e = in.params.real("exponent");
  const mapping::MapSpec* map = &mapping::findMap(mapName(in.params));
  const Environment* env = &in.env;
  if (accurate(in.params)) {
    auto c = std::make_shared<glossy::LobeChain>(glossy::lobeChainOf(in.pre));
    c->mirrorMap = in.pre.texture("u_mirrorMap");
    for (int k = 0; k < 2 * glossy::kShaderInterleave; ++k) c->subMaps.push_back(in.pre.texture("u_lobeMaps" + std::to_string(k)));
    return [=](const Surface& s) { return f0 * glossy::lobeMapLookup(*c, *map, env->envFromWorld * glm::reflect(-s.view, s.normal), e); };
  }
  const float e1 = in.pre.real("u_levelOneExponent"), maxLevel = in.pre.real("u_chainMaxLevel");
  const Texture2D* chain = &in.pre.texture("u_seedChain");
  return [=](const Surface& s) { return f0 * glossyMap(*chain, *map, *env, s, e, e1, maxLevel); };
}

// The same brute-force reference as glossy-cube's (glossy_reference.h).
CpuShader reference(const ShadeInputs& in) { return glossy::glossyReference(in, glossy::parseLobe(in.params.choice("lobe"))); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "glossy-map",
      .family = "glossy",
      .question = kGlossyQuestion,
      .summary = "Glossy reflection from a lat-long or dual paraboloid chain, prefiltered like glossy-cube's (to compare)",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = concat({glossyLobeParams(),
                         {P::choice("map", {"equirect", "paraboloid"}, 0, "layout of the chain (level k: 2 n_k x n_k)").sweeping({1}),
                          P::choice("chain", {"accurate", "seed"}, 0, "accurate: glossy-cube's lobes 4^(1/4) apart in exponent in the map's layout, each with enough texels across its width where the map's texels are widest, RGB9_E5 (lobe_chain.h); seed: one lobe a mip level, 4x apart").sweeping({1})},
                         glossyChainParams("n of level 0, the mirror level (a power of two; accurate chain: the mirror alone, read for e above 1024; its lobes' sizes follow texels_per_sigma)"),
                         {P::real("texels_per_sigma", float(glossy::kMapTexelsPerSigma), 0.5, 6, "texels", "accurate chain: texels across each sharp lobe's width sigma = 1/sqrt(e) where the map's texels are widest, read by Catmull-Rom (lobes e <= 64: 4)")}}),
      .precompute = precompute,
      .glsl = "glossy/glossy_map.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference,
      .precomputeReads = precomputeReads};
}

}  // namespace shadelab::twin::glossy_map
