// Normalised Blinn-Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. GLSL twin: glsl/lighting/blinn_phong.glsl.
#include <cmath>

#include "core/conventions.h"
#include "lighting/brdf_under_lights.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::blinn_phong {

// RTR 3rd ed. §7.6 (normalised Blinn-Phong), RTR 4th ed. §10.6 (ambient).
extern const char* const kFormula =
    "L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0), f = rho/pi + rho_s (s + 8)/(8 pi) max(n.h, 0)^s, h = (l + v)/|l + v|";

// Blinn 1977, normalised as in RTR 3rd ed. §7.6: (s + 8)/(8 pi).
template <class V, class S>
V blinnPhongBrdf(V n, V v, V l, V albedo, V specular, S exponent) {
  const V hv = l + v;
  const S len = glm::length(hv);
  const S nh = len > S(1e-12) ? std::max(glm::dot(n, hv / len), S(0)) : S(0);  // l = -v: no half vector
  return albedo / S(conv::kPi) + specular * ((exponent + S(8)) / (S(8) * S(conv::kPi))) * lobePower(nh, exponent);
}

// The lobe for the shared twin and reference (brdf_under_lights.h).
constexpr auto kLobe = [](auto... a) { return blinnPhongBrdf(a...); };
CpuShader cpuTwin(const ShadeInputs& in) { return brdfUnderLights(in, kLobe); }
CpuShader reference(const ShadeInputs& in) { return brdfUnderLightsReference(in, kLobe); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "blinn-phong",
      .family = "lighting",
      .question = kBrdfLightsQuestion,
      .summary = "Normalised Blinn-Phong (diffuse + lobe) under the scene's lights, plus ambient",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = brdfParams(true, 128),
      .glsl = "lighting/blinn_phong.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .branchTolerances = {kSharpBlinnPhongTolerance},
      .environment = EnvironmentUse::never(),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::blinn_phong
