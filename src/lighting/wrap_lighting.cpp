// Wrap lighting: the cosine "wrapped" past the terminator, for the scene's lights each seen as
// at its centre. GLSL twin: glsl/lighting/wrap_lighting.glsl. Over all normals it reflects
// (1 + c_wrap) times the energy of the plain cosine (tests/test_lights.cpp measures it).
#include <cmath>

#include "lighting/brdf_under_lights.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::wrap_lighting {

// RTR 4th ed. §10.1.
extern const char* const kFormula = "E = sum_k E_Lk max((cos theta_ik + c_wrap) / (1 + c_wrap), 0)";

// RTR 4th ed. §10.1 (wrap lighting, as used for subsurface in GPU Gems ch. 16, Green 2004).
float wrapCosine(float cosTheta, float cWrap) { return std::max((cosTheta + cWrap) / (1.0f + cWrap), 0.0f); }

CpuShader cpuTwin(const ShadeInputs& in) {
  const float c = in.params.real("c_wrap");
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum(0.0f);
    for (const Light& L : lights) {
      glm::vec3 l;
      const glm::vec3 e = lightCentreIrradiance(L, s.position, s.normal, l);
      sum += e * wrapCosine(glm::dot(s.normal, l), c);
    }
    return sum;
  };
}

// Exact: the irradiance integrated over each light's visible solid angle.
CpuShader reference(const ShadeInputs& in) { return lightIrradianceReference(in); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "wrap-lighting",
      .family = "lighting",
      .question = kSphereLightsQuestion,
      .summary = "Wrap lighting: the cosine wrapped past the terminator by c_wrap",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::real("c_wrap", 0.5f, -0.999, 1, "", "how far light wraps past the terminator (0: Lambert; must be > -1)").sweeping({0.0f, 0.25f, 1.0f})},
      .glsl = "lighting/wrap_lighting.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::wrap_lighting
