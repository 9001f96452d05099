// Glossy reflection from a prefiltered lat-long or dual-paraboloid chain (to compare with the
// cube's). GLSL twin: glsl/glossy/glossy_map.glsl.
#include <memory>

#include "glossy/glossy_reference.h"
#include "glossy/prefilter.h"
#include "mapping/maps.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::glossy_map {

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; maps: Blinn & Newell
// 1976 (lat-long), Heidrich & Seidel 1998 (dual paraboloid).
extern const char* const kFormula = "L = F0 * L_k(uv(r)), L_k(r) = int L_env(l) D_k(r.l) dl / int D_k(r.l) dl; D = (r.l)^e (Phong) or exp(-theta^2 e / 2) (Gauss); mip k = 1 + 0.5 log2(e_1 / e)";

const std::string& mapName(const ParamValues& p) { return p.choice("map"); }  // a mapping::allMaps() name

// Level 0: the environment resampled into the map; levels >= 1 filtered from a cube of the base
// size (prefilter.h), texel by texel in the map's own layout.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  glossy::ChainSpec s;
  s.size = p.integer("size");
  s.levels = glossy::chainLevels(p);
  s.lobe = glossy::parseLobe(p.choice("lobe"));
  s.topExponent = p.real("top_exponent");
  glossy::checkSpec(s);
  const mapping::MapSpec& to = mapping::findMap(mapName(p));
  const mapping::MapImage src = mapping::viewMapImage(mapping::findMap("equirect"), env.map, env.path);
  const CubeTexture box =
      CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * s.size, s.size), false);
  Precomputed out;
  out.textures["u_chain"] = glossy::prefilterMap(box, s, to, mapping::resample(src, to, to.aspectW * s.size, to.aspectH * s.size));
  out.floats["u_levelOneExponent"] = float(glossy::levelExponent(s, 1));
  out.floats["u_chainMaxLevel"] = float(s.levels - 1);
  return out;
}

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; lod mapping in prefilter.h.
glm::vec3 glossyMap(const Texture2D& chain, const mapping::MapSpec& map, const Environment& env, const Surface& s, float e, float e1, float maxLevel) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  return chain.sampleLod(map.dirToUv(env.envFromWorld * r), glossy::lodForExponent(e, e1, maxLevel));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const float e = in.params.real("exponent");
  const float e1 = in.pre.real("u_levelOneExponent"), maxLevel = in.pre.real("u_chainMaxLevel");
  const Texture2D* chain = &in.pre.texture("u_chain");
  const mapping::MapSpec* map = &mapping::findMap(mapName(in.params));
  const Environment* env = &in.env;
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
                         {P::choice("map", {"equirect", "paraboloid"}, 0, "layout of the chain (level k: 2 n_k x n_k)").sweeping({1})},
                         glossyChainParams("n of level 0 (a power of two)")}),
      .precompute = precompute,
      .glsl = "glossy/glossy_map.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::glossy_map
