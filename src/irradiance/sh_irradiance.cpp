// Irradiance from spherical harmonics. GLSL twin: glsl/irradiance/sh_irradiance.glsl.
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/ringing_window.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::sh_irradiance {

// Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance Environment Maps".
extern const char* const kFormula =
    "E(n) = sum_lm A_l w_l L_lm Y_lm(n), L_lm = sum L Y_lm dOmega; order 3: E = n^T M n, n = (x, y, z, 1)";

// Projection with exact texel solid angles, zonal convolution with A_l, the window w_l
// (none; Hann, Lanczos: Sloan 2008; deringed: Sloan 2017, the smallest Laplacian window
// w_l = 1 / (1 + lambda l^2 (l+1)^2) that keeps E >= 0).
Precomputed precompute(const Environment& env, const ParamValues& p) {
  const int order = p.integer("order");
  const sh::Coeffs radiance = sh::project(env.map.levels[0], order, glm::transpose(env.envFromWorld));
  // Deringed (Sloan 2017): the window depends on the coefficients, found once here.
  const std::vector<double> w = sh::windowFactors(radiance, sh::Window(p.integer("window")));
  const sh::Coeffs windowed = sh::applyFactors(radiance, w);
  Precomputed pre;
  auto& e = pre.vec3Arrays["u_shIrradiance"];
  for (const glm::dvec3& c : sh::irradianceCoeffs(windowed, sh::Window::None)) e.emplace_back(c);
  if (order == 3) pre.vec3Arrays["u_rhM"] = sh::rhMatrix(windowed), pre.derived.insert("u_rhM");  // from the 27 above
  return pre;
}

// Sloan 2008 recurrence (sh::evaluateFloat) or the R&H quadratic form, then the clamp policy.
glm::vec3 shIrradiance(const Precomputed& pre, glm::vec3 normal, int order, bool clampNegative) {
  const glm::vec3 e = order == 3 ? sh::rhIrradiance(pre.vec3Array("u_rhM"), sh::toShAxes(normal))
                                 : sh::evaluateFloat(pre.vec3Array("u_shIrradiance").data(), order, normal);
  return clampNegative ? glm::max(e, glm::vec3(0.0f)) : e;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const int order = in.params.integer("order");
  const bool clampNegative = in.params.flag("clamp_negative");
  const Precomputed* pre = &in.pre;
  return [=](const Surface& s) { return shIrradiance(*pre, s.normal, order, clampNegative); };
}

// Brute force over every texel (irradiance/ground_truth.h).
CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "sh-irradiance",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Spherical-harmonic irradiance (R&H 2001), any order, windowed (deringed: Sloan 2017); 27 floats at order 3 (3 order^2)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::integer("order", 3, 1, 10, "bands", "bands 0..order-1; 3 = SH9 through the R&H n^T M n form").sweeping({1, 2, 4, 5, 6, 7, 8}),
                 P::integer("window", 0, 0, 3, "", "against ringing: 0 none, 1 Hann, 2 Lanczos (Sloan 2008), 3 deringed (Sloan 2017: the smallest Laplacian window that keeps E >= 0)").sweeping({1, 2, 3}),
                 P::flag("clamp_negative", false, "clamp policy: E = max(E, 0) where ringing makes it negative")},
      .precompute = precompute,
      .glsl = "irradiance/sh_irradiance.glsl",
      .cpu = cpuTwin,
      .tolerance = kShTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::sh_irradiance
