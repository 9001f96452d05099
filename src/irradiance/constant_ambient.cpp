// Constant ambient. GLSL twin: glsl/irradiance/constant_ambient.glsl.
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::constant_ambient {

// RTR 4th ed. §10.6: a material shows c_amb L_A = c_amb E / pi.
extern const char* const kFormula = "E = pi L_A, L_A = the environment's mean radiance or given";

// L_A = (1 / 4pi) sum L dOmega.
Precomputed precompute(const Environment& env, const ParamValues&) {
  Precomputed p;
  p.vec3s["u_envMeanRadiance"] = irradiance::meanRadiance(env).all;
  return p;
}

// RTR 4th ed. §10.6.
glm::vec3 constantAmbient(glm::vec3 la) { return conv::kPi * la; }

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 e = constantAmbient(in.params.flag("from_env") ? in.pre.vec3("u_envMeanRadiance")
                                                                  : in.params.vec("ambient_radiance"));
  return [=](const Surface&) { return e; };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "constant-ambient",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Constant ambient irradiance pi L_A; 3 floats",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when from_env is false"),
                 P::flag("from_env", true, "L_A = the environment's mean radiance (precomputed)")},
      .precompute = precompute,
      .glsl = "irradiance/constant_ambient.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::whenFlag("from_env")};
}

}  // namespace shadelab::twin::constant_ambient
