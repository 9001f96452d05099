// Normalised Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. GLSL twin: glsl/lighting/phong.glsl.
#include <cmath>

#include "core/conventions.h"
#include "lighting/brdf_under_lights.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::phong {

// RTR 3rd ed. §7.6 (normalised Phong), RTR 4th ed. §10.6 (ambient).
extern const char* const kFormula =
    "L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0), f = rho/pi + rho_s (s + 2)/(2 pi) max(r.l, 0)^s, r = 2(n.v)n - v";

// Phong 1975, normalised as in Lewis 1994 (RTR 3rd ed. §7.6): at normal incidence the lobe reflects rho_s.
template <class V, class S>
V phongBrdf(V n, V v, V l, V albedo, V specular, S exponent) {
  const V r = S(2) * glm::dot(n, v) * n - v;
  return albedo / S(conv::kPi) + specular * ((exponent + S(2)) / (S(2) * S(conv::kPi))) *
                                     lobePower(std::max(glm::dot(r, l), S(0)), exponent);
}

// The lobe for the shared twin and reference (brdf_under_lights.h).
constexpr auto kLobe = [](auto... a) { return phongBrdf(a...); };
CpuShader cpuTwin(const ShadeInputs& in) { return brdfUnderLights(in, kLobe); }
CpuShader reference(const ShadeInputs& in) { return brdfUnderLightsReference(in, kLobe); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "phong",
      .family = "lighting",
      .question = kBrdfLightsQuestion,
      .summary = "Normalised Phong (diffuse + lobe) under the scene's lights, plus ambient",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = brdfParams(true, 32),
      .glsl = "lighting/phong.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::phong
