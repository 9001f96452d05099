// Valve's ambient cube. GLSL twin: glsl/irradiance/ambient_cube.glsl.
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ambient_cube {

// McTaggart 2004, "Half-Life 2 / Source Shading" (Valve); faces +X, -X, +Y, -Y, +Z, -Z.
extern const char* const kFormula =
    "E(n) = n_x^2 C[+-x] + n_y^2 C[+-y] + n_z^2 C[+-z], C[k] = sum L max(0, a_k.w) dOmega";

// Each face colour is the environment projected onto the clamped cosine about its axis, i.e.
// the exact irradiance there, so E is exact at the six axes and a white furnace gives pi L.
Precomputed precompute(const Environment& env, const ParamValues&) {
  const irradiance::GroundTruth gt(env);
  Precomputed p;
  auto& c = p.vec3Arrays["u_ambientCube"];
  for (glm::vec3 a : {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, -1, 0),
                      glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)})
    c.emplace_back(gt.irradiance(a));
  return p;
}

// McTaggart 2004.
glm::vec3 ambientCube(const std::vector<glm::vec3>& c, glm::vec3 n) {
  const glm::vec3 n2 = n * n;
  return n2.x * c[n.x < 0.0f ? 1 : 0] + n2.y * c[n.y < 0.0f ? 3 : 2] + n2.z * c[n.z < 0.0f ? 5 : 4];
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<glm::vec3> c = in.pre.vec3Array("u_ambientCube");
  return [=](const Surface& s) { return ambientCube(c, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ambient-cube",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Valve's ambient cube (McTaggart 2004): six colours along +-x, +-y, +-z; 18 floats",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {},
      .precompute = precompute,
      .glsl = "irradiance/ambient_cube.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::ambient_cube
