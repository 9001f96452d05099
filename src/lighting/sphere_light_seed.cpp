// Sphere lights by the seed's formula: each sphere as at its centre, E_L = pi (r^2/d^2) L
// (r^2/d^2 capped at 1 on or inside the sphere), times the clamped cosine; it shades the sphere
// lights only (its registry row). GLSL twin: glsl/lighting/sphere_light_seed.glsl.
// Where the sphere dips below the horizon it is wrong (too dark above the terminator, no light
// past it): compare it with sphere-light-exact or its reference.
#include <cmath>

#include "lighting/brdf_under_lights.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::sphere_light_seed {

// RTR 4th ed. §10.1.
extern const char* const kFormula = "E = sum_k pi (r_k^2 / d_k^2) L_k max(cos theta_k, 0)";

// RTR 4th ed. §10.1: the sphere light as a point light of intensity pi r^2 L.
glm::vec3 sphereLightSeed(const Light& L, glm::vec3 p, glm::vec3 n) {
  glm::vec3 l;
  const glm::vec3 e = lightCentreIrradiance(L, p, n, l);
  return e * std::max(glm::dot(n, l), 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum(0.0f);
    for (const Light& L : lights) sum += sphereLightSeed(L, s.position, s.normal);
    return sum;
  };
}

// Exact: the irradiance integrated over each sphere's visible cap.
CpuShader reference(const ShadeInputs& in) { return lightIrradianceReference(in); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "sphere-light-seed",
      .family = "lighting",
      .question = kSphereLightsQuestion,
      .summary = "Sphere lights as points: E = pi r^2/d^2 L cos (wrong near the horizon)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {},
      .glsl = "lighting/sphere_light_seed.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Sphere}),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::sphere_light_seed
