// GGX environment light by the split sum. C++ twin: src/glossy/ggx_split_sum.cpp.
// Karis 2013, "Real Shading in Unreal Engine 4"; multiple scattering: Fdez-Aguera 2019:
//   L = P(r, roughness) (F0 A + B) [+ FmsEms E(n) / pi], P = int L D (r.l) dl / int D (r.l) dl from the chain at lod(roughness), (A, B) = DFG(n.v, roughness)
#include "brdf/dfg.glsl"
#include "brdf/ggx_microfacet.glsl"
#include "glossy/split_sum.glsl"
#include "sh/sh.glsl"

uniform float u_roughness;        // perceptual; alpha = roughness^2
uniform vec3 u_f0;
uniform bool u_multiscatter;
uniform int u_prefilter;          // precompute: blocks, importance sampling (FIS) or the exact convolution
uniform int u_samples;            // precompute
uniform int u_mip_mapping;        // MIP_MAPPING_LINEAR or MIP_MAPPING_QUADRATIC
uniform int u_size;               // precompute
uniform int u_levels;             // precompute
uniform int u_dfg;                // DFG_TABLE (the lab's) or DFG_KARIS (Karis's analytic fit)
uniform int u_dfg_size;           // precompute
uniform int u_dfg_depth;          // precompute: 8-bit, half or float
uniform samplerCube u_chain;      // precomputed GGX chain
uniform float u_chainMaxLevel;    // precomputed: levels - 1
uniform sampler2D u_dfgTable;     // precomputed (A, B) over (n.v, roughness)
uniform vec3 u_rhM[16];           // precomputed: R&H 2001 irradiance matrix (the multiple-scattering light)

// Karis 2014, "Physically Based Shading on Mobile" (EnvBRDFApprox).
vec2 karisDfgApprox(float roughness, float nv) {
  vec4 r = roughness * vec4(-1.0, -0.0275, -0.572, 0.022) + vec4(1.0, 0.0425, 1.04, -0.04);
  float a004 = min(r.x * r.x, exp2(-9.28 * nv)) * r.x + r.y;
  return vec2(-1.04, 1.04) * a004 + r.zw;
}

// Fdez-Aguera 2019, sec. 4: FmsEms = E_ms FssEss F_avg / (1 - E_ms F_avg).
vec3 multiscatterWeight(vec3 f0, float a, float b) {
  vec3 fssEss = f0 * a + vec3(b);
  float ems = 1.0 - (a + b);
  vec3 favg = f0 + (vec3(1.0) - f0) / 21.0;
  return ems * fssEss * favg / (vec3(1.0) - ems * favg);
}

vec2 splitSumDfgLookup(float nv, float roughness) {
  return u_dfg == DFG_TABLE ? textureLod(u_dfgTable, dfgTableUv(nv, roughness, vec2(textureSize(u_dfgTable, 0))), 0.0).rg
                           : karisDfgApprox(roughness, nv);
}

vec3 ggxSplitSum(Surface s, float roughness, vec3 f0, bool multiscatter) {
  vec3 r = reflect(-s.view, s.normal);
  float nv = clamp(dot(s.normal, s.view), 0.0, 1.0);
  vec3 prefiltered = textureLod(u_chain, u_envFromWorld * r, lodForRoughness(roughness, u_mip_mapping, u_chainMaxLevel)).rgb;
  vec2 ab = splitSumDfgLookup(nv, roughness);
  vec3 l = prefiltered * (f0 * ab.x + vec3(ab.y));
  if (multiscatter) {
    vec3 e = max(rhIrradiance(u_rhM, vec3(s.normal.z, s.normal.x, s.normal.y)), vec3(0.0));
    l += multiscatterWeight(f0, ab.x, ab.y) * e / PI;
  }
  return l;
}

vec3 shade(Surface s) { return ggxSplitSum(s, u_roughness, u_f0, u_multiscatter); }
