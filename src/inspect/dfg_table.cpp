// The split sum's DFG table drawn on the object: (A, B) at the pixel's n.v and the chosen
// roughness, their sum (the directional albedo E_ss), or the table's error against the exact values
// (its size and bit depth). GLSL twin: glsl/inspect/dfg_table.glsl.
#include <algorithm>
#include <functional>
#include <string>

#include "brdf/dfg.h"
#include "core/colormap.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::dfg_table {

// Karis 2013, "Real Shading in Unreal Engine 4", eq. 8 (brdf/dfg.h).
extern const char* const kFormula =
    "colour = (A, B, 0) | (A + B) grey | diverging((table - exact) / scale), (A, B) = DFG(n.v, roughness)";

// The exact values beside the table: float, finer than the largest table, by the quadrature
// (ggx::splitSumDfg at 48 nodes: within 2e-5 of 512 from n.v = 0.02, 1e-4 below; tests/test_split_sum.cpp).
constexpr int kExactSize = 192, kExactNodes = 48;

// The exact table is the same at every size and depth: a shared part, made once for them all.
Precomputed precomputeShared(const Environment&, const ParamValues& p, const PrecomputeParts& parts) {
  Precomputed out = parts("exact size=" + std::to_string(kExactSize) + " nodes=" + std::to_string(kExactNodes), [] {
    Precomputed exact;
    exact.textures["u_dfgExact"] = dfg::table(kExactSize, dfg::Depth::Float, kExactNodes);
    return exact;
  }, [](const Precomputed& part) -> std::string {
    // A kept part holds the table at its size (a store refuses one that does not).
    const auto t = part.textures.find("u_dfgExact");
    if (t == part.textures.end()) return "the exact DFG part lacks its table";
    if (t->second.levels.empty() || t->second.levels[0].width != kExactSize || t->second.levels[0].height != kExactSize)
      return "the exact DFG table is not " + std::to_string(kExactSize) + " texels square";
    return "";
  });
  out.textures["u_dfgTable"] = dfg::table(p.integer("size"), dfg::parseDepth(p.choice("depth")));
  return out;
}

// Without a store: the part made on the spot.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeShared(env, p, [](const std::string&, const std::function<Precomputed()>& make, const PartCheck&) { return make(); });
}

// The `show` choice (GLSL: SHOW_* of technique/choices.glsl).
enum class Show { AAndB, Albedo, Error };

glm::vec3 dfgTable(const Texture2D& table, const Texture2D& exact, float nv, float roughness, Show show, float scale) {
  const glm::vec2 ab(table.bilinear(0, dfg::tableUv(nv, roughness, table.levels[0].width)));
  if (show == Show::AAndB) return {ab, 0.0f};
  if (show == Show::Albedo) return glm::vec3(ab.x + ab.y);
  const glm::vec2 d = ab - glm::vec2(exact.bilinear(0, dfg::tableUv(nv, roughness, exact.levels[0].width)));
  const float e = std::abs(d.x) >= std::abs(d.y) ? d.x : d.y;
  return divergingColor(e / scale);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* table = &in.pre.texture("u_dfgTable");
  const Texture2D* exact = &in.pre.texture("u_dfgExact");
  const float roughness = in.params.real("roughness"), scale = in.params.real("error_scale");
  const Show show = in.params.choiceAs<Show>("show", {{"A and B", Show::AAndB}, {"albedo", Show::Albedo}, {"error", Show::Error}});
  return [=](const Surface& s) { return dfgTable(*table, *exact, glm::dot(s.normal, s.view), roughness, show, scale); };
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "dfg-table",
      .family = "inspect",
      .summary = "The split sum's DFG table (A, B) at the pixel's n.v and a roughness, its sum, or its error from size and bit depth",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::real("roughness", 0.5f, 0, 1, "", "perceptual roughness of the table's row shown").shading(),
                 P::integer("size", 32, 16, 128, "texels", "side of the table").sweeping({16, 128}),
                 P::choice("depth", {"8-bit", "half", "float"}, 0, "storage of the table"),
                 P::choice("show", {"A and B", "albedo", "error"}, 0, "red A, green B | E_ss = A + B | table - exact, blue < 0 < red over +-error_scale").shading(),
                 P::real("error_scale", 0.004f, 1e-5, 1, "", "show = error: the colour range (1/255 = 0.0039, an 8-bit step)").shading()},
      .precompute = precompute,
      .precomputeShared = precomputeShared,
      .glsl = "inspect/dfg_table.glsl",
      .cpu = cpuTwin,
      .tolerance = kTableTolerance,  // bilinear lookups in smooth tables
      .environment = EnvironmentUse::never()};
}

}  // namespace shadelab::twin::dfg_table
