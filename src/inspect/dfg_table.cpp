// The split sum's DFG table drawn on the object: (A, B) at the pixel's n.v and the chosen
// roughness, their sum (the directional albedo E_ss), or the table's error against the exact values
// (its size and bit depth). GLSL twin: glsl/inspect/dfg_table.glsl.
#include <algorithm>

#include "brdf/dfg.h"
#include "core/colormap.h"
#include "technique/technique.h"

namespace shadelab::twin::dfg_table {

// Karis 2013, "Real Shading in Unreal Engine 4", eq. 8 (brdf/dfg.h).
extern const char* const kFormula =
    "colour = (A, B, 0) | (A + B) grey | diverging((table - exact) / scale), (A, B) = DFG(n.v, roughness)";

// The exact values beside the table: float, finer than the largest table, by the quadrature
// (ggx::splitSumDfg at 48 nodes: within 2e-5 of 512 from n.v = 0.02, 1e-4 below; tests/test_split_sum.cpp).
constexpr int kExactSize = 192, kExactNodes = 48;

Precomputed precompute(const Environment&, const ParamValues& p) {
  Precomputed out;
  out.textures["u_dfgTable"] = dfg::table(p.integer("size"), dfg::Depth(p.integer("depth")));
  out.textures["u_dfgExact"] = dfg::table(kExactSize, dfg::Depth::Float, kExactNodes);
  return out;
}

glm::vec3 dfgTable(const Texture2D& table, const Texture2D& exact, float nv, float roughness, int show, float scale) {
  const glm::vec2 uv(std::clamp(nv, 0.0f, 1.0f), roughness);
  const glm::vec2 ab(table.bilinear(0, uv));
  if (show == 0) return {ab, 0.0f};
  if (show == 1) return glm::vec3(ab.x + ab.y);
  const glm::vec2 d = ab - glm::vec2(exact.bilinear(0, uv));
  const float e = std::abs(d.x) >= std::abs(d.y) ? d.x : d.y;
  return divergingColor(e / scale);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* table = &in.pre.texture("u_dfgTable");
  const Texture2D* exact = &in.pre.texture("u_dfgExact");
  const float roughness = in.params.real("roughness"), scale = in.params.real("error_scale");
  const int show = in.params.integer("show");
  return [=](const Surface& s) { return dfgTable(*table, *exact, glm::dot(s.normal, s.view), roughness, show, scale); };
}

}  // namespace shadelab::twin::dfg_table
