// One directional light on a Lambert surface plus constant ambient.
// GLSL twin: glsl/lighting/lambert_directional.glsl.
#include <cmath>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::lambert_directional {

// RTR 4th ed. §10.6 (ambient) and §5.2 (directional light): f = rho / pi.
extern const char* const kFormula = "L_o(v) = c_amb * L_A + (rho / pi) * E_L * max(n.l, 0)";

glm::vec3 lambertDirectional(glm::vec3 n, glm::vec3 l, glm::vec3 albedo, glm::vec3 irradiance,
                             glm::vec3 ambientReflectance, glm::vec3 ambientRadiance) {
  return ambientReflectance * ambientRadiance + (albedo / conv::kPi) * irradiance * std::max(glm::dot(n, l), 0.0f);
}

// L_A from the environment: its mean radiance, (1 / 4pi) sum L dOmega over the lat-long texels.
Precomputed precompute(const Environment& env, const ParamValues&) {
  const Image& img = env.map.levels[0];
  glm::dvec3 sum(0.0);
  double omega = 0.0;
  for (int j = 0; j < img.height; ++j) {
    const double dw = mapping::equirectTexelSolidAngle(j, img.width, img.height);
    glm::dvec3 row(0.0);
    for (int i = 0; i < img.width; ++i) row += glm::dvec3(img.at(i, j));
    sum += row * dw;
    omega += dw * img.width;
  }
  Precomputed p;
  p.vec3s["u_envMeanRadiance"] = glm::vec3(sum / omega);
  return p;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 albedo = in.params.vec("albedo"), l = in.params.vec("light_direction");
  const glm::vec3 el = in.params.vec("light_irradiance"), camb = in.params.vec("ambient_reflectance");
  const glm::vec3 la = in.params.flag("ambient_from_env") ? in.pre.vec3("u_envMeanRadiance")
                                                          : in.params.vec("ambient_radiance");
  return [=](const Surface& s) { return lambertDirectional(s.normal, l, albedo, el, camb, la); };
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "lambert-directional",
      .family = "lighting",
      .summary = "One directional light on a Lambert surface, plus constant ambient",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::color("albedo", {0.6f, 0.6f, 0.6f}, 0, 1, "", "diffuse reflectance rho"),
                 P::direction("light_direction", {0.5f, 1.0f, 0.6f}, "towards the light (normalised)"),
                 P::color("light_irradiance", {2.5f, 2.4f, 2.2f}, 0, 1e6, "W/m^2", "E_L, irradiance on a surface facing the light"),
                 P::color("ambient_reflectance", {0.6f, 0.6f, 0.6f}, 0, 1, "", "c_amb, the material's ambient colour (Lambert: R_A = albedo)"),
                 P::color("ambient_radiance", {0.1f, 0.1f, 0.1f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when ambient_from_env is false"),
                 P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)")},
      .precompute = precompute,
      .glsl = "lighting/lambert_directional.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .environment = EnvironmentUse::whenFlag("ambient_from_env")};
}

}  // namespace shadelab::twin::lambert_directional
