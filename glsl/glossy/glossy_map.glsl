// Glossy reflection from a prefiltered lat-long or dual-paraboloid chain. C++ twin: src/glossy/glossy_map.cpp.
// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; maps: Blinn & Newell 1976, Heidrich & Seidel 1998:
//   L = F0 * L_k(uv(r)), L_k(r) = int L_env(l) D_k(r.l) dl / int D_k(r.l) dl; D = (r.l)^e (Phong) or exp(-theta^2 e / 2) (Gauss); mip k = 1 + 0.5 log2(e_1 / e)
#include "glossy/prefilter.glsl"
#include "mapping/equirect.glsl"
#include "mapping/sphere2d.glsl"
#include "glossy/lobe_map.glsl"

uniform vec3 u_reflectance;
uniform float u_exponent;
uniform int u_lobe;              // precompute: LOBE_* (technique/choices.glsl)
uniform int u_map;               // MAP_EQUIRECT or MAP_PARABOLOID (technique/choices.glsl)
uniform int u_size;              // precompute
uniform int u_levels;            // precompute
uniform float u_top_exponent;    // precompute
uniform int u_chain;             // precompute: CHAIN_*
uniform float u_texels_per_sigma;  // precompute
uniform sampler2D u_seedChain;   // precomputed: the seed chain
uniform float u_levelOneExponent;  // precomputed: e_1
uniform float u_chainMaxLevel;     // precomputed: levels - 1

// Kautz et al. 2000, "A Unified Approach to Prefiltered Environment Maps"; lod mapping in prefilter.h.
vec3 glossyMap(Surface s, float e, float e1, float maxLevel) {
  vec3 d = u_envFromWorld * reflect(-s.view, s.normal);
  vec2 uv = u_map == MAP_EQUIRECT ? equirectDirToUv(d) : paraboloidDirToUv(d);
  if (u_chain == CHAIN_ACCURATE) return lobeMapLookup(uv, e, u_map == MAP_EQUIRECT);
  return textureLod(u_seedChain, uv, lodForExponent(e, e1, maxLevel)).rgb;
}

vec3 shade(Surface s) { return u_reflectance * glossyMap(s, u_exponent, u_levelOneExponent, u_chainMaxLevel); }
