// Sphere lights, exact: the irradiance of each sphere's visible cap, clipped by the horizon,
// in closed form; it shades the sphere lights only (its registry row).
// GLSL twin: glsl/lighting/sphere_light_exact.glsl. Its reference is the quadrature over the
// cap (tests/test_lights.cpp holds the two to 1e-5).
#include <cmath>

#include "core/conventions.h"
#include "lighting/brdf_under_lights.h"
#include "scene/lights/sphere.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::sphere_light_exact {

// Snyder 1996; Frostbite 2014 §4.7.2.
extern const char* const kFormula =
    "E = L pi sin^2(s) cos(t) if cos^2(t) > sin^2(s), else L [(cos(t) acos(y) - x sin(t) sqrt(1 - y^2)) sin^2(s) "
    "+ atan(sin(t) sqrt(1 - y^2) / x)], sin^2(s) = r^2/d^2, x = sqrt(1/sin^2(s) - 1), y = -x cos(t)/sin(t)";

// Snyder 1996, Frostbite 2014 §4.7.2: one sphere light (inside it: pi L).
glm::vec3 sphereLightExact(const Light& L, glm::vec3 p, glm::vec3 n) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight), r2 = L.radius * L.radius;
  if (d2 <= 0.0f) return r2 > 0.0f ? conv::kPi * L.emission : glm::vec3(0.0f);
  return L.emission * float(sphereIrradianceExact(double(r2) / d2, glm::dot(n, toLight) / std::sqrt(d2)));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum(0.0f);
    for (const Light& L : lights) sum += sphereLightExact(L, s.position, s.normal);
    return sum;
  };
}

// Exact by another route: the irradiance integrated over each sphere's visible cap.
CpuShader reference(const ShadeInputs& in) { return lightIrradianceReference(in); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "sphere-light-exact",
      .family = "lighting",
      .question = kSphereLightsQuestion,
      .summary = "Sphere lights, exact horizon-clipped irradiance (Snyder 1996)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {},
      .glsl = "lighting/sphere_light_exact.glsl",
      .cpu = cpuTwin,
      .tolerance = kTerminatorTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Sphere})};
}

}  // namespace shadelab::twin::sphere_light_exact
