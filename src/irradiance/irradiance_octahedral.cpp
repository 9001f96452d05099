// Octahedral irradiance map: E precomputed at the normal through each texel centre of an n x n
// octahedral map (mapping/sphere2d.h, +Y at the centre), looked up by the normal with bilinear
// filtering at level 0; beside the lat-long map and the cube, the layout that probes store.
// GLSL twin: glsl/irradiance/irradiance_octahedral.glsl.
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "mapping/maps.h"
#include "mapping/sphere2d.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::irradiance_octahedral {

// Engelhardt & Dachsbacher 2008 (octahedral maps); Miller & Hoffman 1984; RTR 4th ed. §10.6.1.
extern const char* const kFormula =
    "E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per octahedral texel centre (n x n), bilinear lookup";

enum Method { kBruteForce = 0, kSh = 1 };

// kBruteForce: every source texel at each map texel (irradiance/ground_truth.h). kSh: project to
// SH, convolve with A_l, evaluate at each texel (Ramamoorthi & Hanrahan 2001).
Image irradianceOctahedralImage(const Environment& env, int n, int method, int order) {
  const mapping::MapSpec& map = mapping::findMap("octahedral");
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  std::vector<glm::vec3> normals;  // world directions through the texel centres, rows top down
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      glm::vec3 d;
      map.uvToDir({(i + 0.5f) / n, (j + 0.5f) / n}, d);
      normals.push_back(worldFromMap * glm::normalize(d));
    }
  const std::vector<glm::dvec3> e =
      method == kSh ? irradiance::shIrradiance(env, order, normals) : irradiance::GroundTruth(env).irradiance(normals);
  Image img(n, n);
  for (size_t k = 0; k < e.size(); ++k) img.pixels[k] = glm::vec3(e[k]);
  return img;
}

Precomputed precompute(const Environment& env, const ParamValues& p) {
  const mapping::MapSpec& map = mapping::findMap("octahedral");
  Precomputed pre;
  pre.textures["u_irradianceOctahedral"] = Texture2D::fromImage(
      irradianceOctahedralImage(env, p.integer("size"), p.integer("method"), p.integer("sh_order")), map.wrapS, map.wrapT, false);
  return pre;
}

glm::vec3 irradianceOctahedral(const Texture2D& map, const glm::mat3& envFromWorld, glm::vec3 n) {
  return map.sampleLod(mapping::octahedralDirToUv(envFromWorld * n), 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* map = &in.pre.texture("u_irradianceOctahedral");
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  return [=](const Surface& s) { return irradianceOctahedral(*map, envFromWorld, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "irradiance-octahedral",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Octahedral irradiance map (n x n) of the environment, looked up by the normal (bilinear)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::integer("size", 16, 2, 256, "texels", "map side n (n^2 texels)").sweeping({8, 32, 64}),
                 P::integer("method", 1, 0, 1, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order"),
                 P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order")},
      .precompute = precompute,
      .glsl = "irradiance/irradiance_octahedral.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::irradiance_octahedral
