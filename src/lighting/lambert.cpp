// Lambert surface under the scene's lights, each seen as at its centre, plus constant ambient.
// GLSL twin: glsl/lighting/lambert.glsl.
#include <cmath>

#include "core/conventions.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::lambert {

// Lambert 1760 and RTR 4th ed. §10.6 (ambient), f = rho / pi.
extern const char* const kFormula = "L_o(v) = c_amb L_A + sum_k (rho / pi) E_Lk max(n.l_k, 0)";

// Lambert 1760 (f = rho / pi): the Lambertian BRDF's share of one light.
glm::vec3 lambertLight(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3 albedo) {
  glm::vec3 l;
  const glm::vec3 e = lightCentreIrradiance(L, p, n, l);
  return (albedo / conv::kPi) * e * std::max(glm::dot(n, l), 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 albedo = in.params.vec("albedo");
  const glm::vec3 ambient = in.params.vec("ambient_reflectance") * in.params.vec("ambient_radiance");
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum = ambient;
    for (const Light& L : lights) sum += lambertLight(L, s.position, s.normal, albedo);
    return sum;
  };
}

// Exact: (rho / pi) times the irradiance integrated over each light's visible solid angle.
CpuShader reference(const ShadeInputs& in) {
  const glm::vec3 albedo = in.params.vec("albedo");
  const glm::vec3 ambient = in.params.vec("ambient_reflectance") * in.params.vec("ambient_radiance");
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const GaussLegendre rule(kReferenceOrder * std::max(in.referenceQuality, 1));
  return [=](const Surface& s) {
    const glm::dvec3 e = referenceIrradiance(lights, s.position, s.normal, rule);
    return ambient + albedo / conv::kPi * glm::vec3(e);
  };
}

// The scene's lights ([[lights]], src/scene/lights.h); references integrate each light's visible solid angle.
Technique row() {
  return {
      .name = "lambert",
      .family = "lighting",
      .question = kBrdfLightsQuestion,
      .summary = "Lambert surface under the scene's lights (each at its centre), plus ambient",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = brdfParams(false, 0),
      .glsl = "lighting/lambert.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::lambert
