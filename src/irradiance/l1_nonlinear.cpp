// L1 SH with Geomerics' non-linear reconstruction. GLSL twin: glsl/irradiance/l1_nonlinear.glsl.
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::l1_nonlinear {

// Hazel & Doran (Geomerics, for Enlighten), "Reconstructing diffuse lighting from L1 SH"; Hazel 2017,
// "Converting SH radiance to irradiance": R0, R1 are the radiance's mean and first moment, so
// |R1| <= R0; the linear form pi (R0 + 2 R1.n) goes negative for |R1| > R0 / 2, this one never.
extern const char* const kFormula =
    "E(n) = pi R0 (a + (1 - a)(p + 1) q^p), q = (1 + n.R1/|R1|) / 2, p = 1 + 2 |R1|/R0, "
    "a = (1 - |R1|/R0) / (1 + |R1|/R0); R0 = (1/4pi) int L dw, R1 = (1/4pi) int w L dw, per channel";

// From the L1 projection: R0 = Y_00 L_00 (the mean), R1 = L_1m / (4 pi 0.488603) = L_1m / sqrt(12 pi)
// in lab axes (Y_1^-1, Y_1^0, Y_1^1 = 0.488603 (x, y, z), sh/sh.h). Four RGB values: 12 floats.
Precomputed precompute(const Environment& env, const ParamValues&) {
  const sh::Coeffs c = sh::project(env.map.levels[0], 2, glm::transpose(env.envFromWorld));
  const double r1 = 1.0 / std::sqrt(12.0 * conv::kPiD);
  Precomputed pre;
  pre.vec3Arrays["u_l1Moments"] = {glm::vec3(c[0] * 0.282094791773878143), glm::vec3(c[sh::index(1, -1)] * r1),
                                   glm::vec3(c[sh::index(1, 0)] * r1), glm::vec3(c[sh::index(1, 1)] * r1)};
  return pre;
}

// Hazel & Doran's model for one channel: its mean over the sphere is pi R0 (the integral of q^p
// is 4 pi / (p + 1)), and to first order in |R1|/R0 it is the linear pi (R0 + 2 R1.n).
float l1NonLinear(float r0, glm::vec3 r1, glm::vec3 n) {
  if (!(r0 > 0.0f)) return 0.0f;
  const float len = glm::length(r1);
  if (len <= 1e-7f * r0) return conv::kPi * r0;
  const float r = std::min(len / r0, 1.0f);
  const float q = std::clamp(0.5f * (1.0f + glm::dot(r1 / len, n)), 0.0f, 1.0f);
  const float p = 1.0f + 2.0f * r, a = (1.0f - r) / (1.0f + r);
  return conv::kPi * r0 * (a + (1.0f - a) * (p + 1.0f) * std::pow(q, p));
}

glm::vec3 l1Irradiance(const std::vector<glm::vec3>& m, glm::vec3 n) {
  glm::vec3 e;
  for (int c = 0; c < 3; ++c) e[c] = l1NonLinear(m[0][c], glm::vec3(m[1][c], m[2][c], m[3][c]), n);
  return e;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<glm::vec3> m = in.pre.vec3Array("u_l1Moments");
  return [=](const Surface& s) { return l1Irradiance(m, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "l1-nonlinear",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "L1 SH with Geomerics' non-linear reconstruction (Hazel & Doran, Enlighten; Hazel 2017): never negative; 12 floats",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {},
      .precompute = precompute,
      .glsl = "irradiance/l1_nonlinear.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::l1_nonlinear
