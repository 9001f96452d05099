// ZH3: L1 SH plus one quadratic zonal coefficient. GLSL twin: glsl/irradiance/zh3.glsl.
#include <cmath>

#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::zh3 {

// Roughton, Sloan, Silvennoinen, Iwanicki, Shirley, "ZH3: Quadratic Zonal Harmonics", I3D 2024:
// the band-2 zonal harmonic about the L1 direction a (the luminance-weighted L1, or each
// channel's own), its coefficient z stored (the projection onto Y_2^0(a.w)) or hallucinated from
// L1 alone by the paper's curve fit z = L_00 r (0.08 + 0.6 r), r = |L1.a| / L_00.
extern const char* const kFormula =
    "E(n) = pi Y00 L00 + (2pi/3) Y1 L1.n + (pi/4) z Y20(a.n), a = L1/|L1|, z = sqrt(4pi/5) sum_m L2m Y2m(a), "
    "Y20(t) = sqrt(5/16pi) (3t^2 - 1)";

constexpr glm::vec3 kLuminance(0.2126f, 0.7152f, 0.0722f);  // Rec. 709, as the paper's luminance axis

// L1 as a lab vector per channel: (Y_1^-1, Y_1^0, Y_1^1) = 0.488603 (x, y, z) (sh/sh.h).
glm::vec3 l1Of(const std::vector<glm::vec3>& c, int channel) { return {c[1][channel], c[2][channel], c[3][channel]}; }

// The `axis` and `zonal` choices (GLSL: AXIS_* and ZONAL_* of technique/choices.glsl).
enum class Axis { Luminance, PerChannel };
Axis axisOf(const ParamValues& p) {
  return p.choiceAs<Axis>("axis", {{"luminance", Axis::Luminance}, {"per-channel", Axis::PerChannel}});
}
bool hallucinated(const ParamValues& p) { return p.choiceAs<bool>("zonal", {{"stored", false}, {"hallucinated", true}}); }

// The zonal axis of `channel`: the luminance axis or the channel's own; +Y when L1 is 0.
glm::vec3 zonalAxis(const std::vector<glm::vec3>& c, Axis axis, int channel) {
  const glm::vec3 v = axis == Axis::Luminance ? glm::vec3(glm::dot(c[1], kLuminance), glm::dot(c[2], kLuminance), glm::dot(c[3], kLuminance))
                                : l1Of(c, channel);
  const float len = glm::length(v);
  return len > 0.0f ? v / len : glm::vec3(0, 1, 0);
}

// L_00 and the L1 coefficients in lab order (4 RGB values, 12 floats), and with zonal = stored
// the zonal coefficient per channel along its axis (3 more: 15 floats).
Precomputed precompute(const Environment& env, const ParamValues& p) {
  const sh::Coeffs c = sh::project(env.map.levels[0], 3, glm::transpose(env.envFromWorld));
  Precomputed pre;
  auto& l = pre.vec3Arrays["u_zh3L1"];
  l = {glm::vec3(c[0]), glm::vec3(c[sh::index(1, -1)]), glm::vec3(c[sh::index(1, 0)]), glm::vec3(c[sh::index(1, 1)])};
  if (!hallucinated(p)) {
    glm::vec3 z;
    for (int ch = 0; ch < 3; ++ch) {
      const glm::dvec3 a(zonalAxis(l, axisOf(p), ch));
      double s = 0;
      for (int m = -2; m <= 2; ++m) s += c[sh::index(2, m)][ch] * sh::basisReference(2, m, a);
      z[ch] = float(std::sqrt(4.0 * conv::kPiD / 5.0) * s);
    }
    pre.vec3s["u_zh3Zonal"] = z;
  }
  return pre;
}

// Roughton et al. 2024, eq. 5 (irradiance) with the hallucination of section 5.
glm::vec3 zh3Irradiance(const std::vector<glm::vec3>& c, glm::vec3 stored, bool hallucinate, Axis axis, glm::vec3 n) {
  constexpr float y00 = 0.282094791773878143f, y1 = 0.488602511902919921f, y20 = 0.315391565252520050f;  // sqrt(5/16pi)
  glm::vec3 e;
  for (int ch = 0; ch < 3; ++ch) {
    const glm::vec3 a = zonalAxis(c, axis, ch), l1 = l1Of(c, ch);
    float z = stored[ch];
    if (hallucinate) {
      const float r = c[0][ch] > 0.0f ? std::abs(glm::dot(l1, a)) / c[0][ch] : 0.0f;
      z = c[0][ch] * r * (0.08f + 0.6f * r);
    }
    const float t = glm::dot(a, n);
    e[ch] = conv::kPi * y00 * c[0][ch] + (2.0f * conv::kPi / 3.0f) * y1 * glm::dot(l1, n) +
            (conv::kPi / 4.0f) * z * y20 * (3.0f * t * t - 1.0f);
  }
  return e;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<glm::vec3> c = in.pre.vec3Array("u_zh3L1");
  const bool hallucinate = hallucinated(in.params);
  const glm::vec3 z = hallucinate ? glm::vec3(0.0f) : in.pre.vec3("u_zh3Zonal");
  const Axis axis = axisOf(in.params);
  return [=](const Surface& s) { return zh3Irradiance(c, z, hallucinate, axis, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "zh3",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "ZH3 (Roughton et al., I3D 2024): L1 SH plus one quadratic zonal coefficient along the L1 axis; 15 floats (12 hallucinated)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::choice("zonal", {"stored", "hallucinated"}, 0, "the zonal coefficient: projected and stored (3 floats), or hallucinated from L1 by the paper's curve fit (none)").sweeping({1}),
                 P::choice("axis", {"luminance", "per-channel"}, 0, "the zonal axis: the luminance-weighted L1 direction (one for all channels, no colour fringes), or each channel's own").sweeping({1})},
      .precompute = precompute,
      .glsl = "irradiance/zh3.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::zh3
