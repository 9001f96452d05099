// Light vector: the scene's lights reduced at each point to one vector e(p) (per colour
// channel, or one direction and a colour), E(p, n) = max(n.e(p), 0).
// GLSL twin: glsl/lighting/light_vector.glsl.
//
// Coloured variant: per_channel = true (the default) keeps one vector per channel, so that the
// result equals sum_k E_Lk max(n.l_k, 0) exactly wherever every light is above the horizon
// (the sum of dot products is linear per channel). per_channel = false keeps one
// luminance-weighted direction and one colour: cheaper, but two lights of different colours
// then give the same hue on every normal.
#include <cmath>

#include "lighting/brdf_under_lights.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::light_vector {

// RTR 4th ed. §10.1.
extern const char* const kFormula = "e(p) = sum_k E_Lk l_k,  E(p, n) = n . e(p)";

const glm::vec3 kLuma(0.2126f, 0.7152f, 0.0722f);  // Rec. 709 luminance weights

// RTR 4th ed. §10.1: the summed light vector per channel (rows: r, g, b), clamped dot.
glm::vec3 lightVectorIrradiance(glm::vec3 n, glm::vec3 eR, glm::vec3 eG, glm::vec3 eB) {
  return glm::max(glm::vec3(glm::dot(n, eR), glm::dot(n, eG), glm::dot(n, eB)), glm::vec3(0.0f));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const bool perChannel = in.params.flag("per_channel");
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 eR(0.0f), eG(0.0f), eB(0.0f), e(0.0f), colour(0.0f);
    float luma = 0.0f;
    for (const Light& L : lights) {
      glm::vec3 l;
      const glm::vec3 el = lightCentreIrradiance(L, s.position, s.normal, l);
      eR += el.r * l;
      eG += el.g * l;
      eB += el.b * l;
      const float y = glm::dot(el, kLuma);
      e += y * l;
      colour += el;
      luma += y;
    }
    if (perChannel) return lightVectorIrradiance(s.normal, eR, eG, eB);
    return (luma > 0.0f ? colour / luma : glm::vec3(0.0f)) * std::max(glm::dot(s.normal, e), 0.0f);
  };
}

namespace {
const DomainCase kBelowHorizon{
    "below-horizon",
    "a light below the horizon: the light vector sums n.l before the one clamp, so its negative share subtracts from "
    "the lights above it; the method's value, marked",
    false};

// The centre methods' cases, and a light whose centre is below the horizon.
const DomainCase* domain(const ParamValues& p, const Light& L, const Surface& s) {
  if (const DomainCase* c = centreDomain(p, L, s)) return c;
  glm::vec3 l;
  const glm::vec3 e = lightCentreIrradiance(L, s.position, s.normal, l);
  return glm::dot(s.normal, l) < 0.0f && glm::dot(e, e) > 0.0f ? &kBelowHorizon : nullptr;
}
}  // namespace

// Exact: the irradiance integrated over each light's visible solid angle.
CpuShader reference(const ShadeInputs& in) { return lightIrradianceReference(in); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "light-vector",
      .family = "lighting",
      .question = kSphereLightsQuestion,
      .summary = "All lights reduced to one light vector e(p) per point, E = n.e",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::flag("per_channel", true, "one vector per colour channel (false: one luminance-weighted vector and a colour)").sweeping({false})},
      .glsl = "lighting/light_vector.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .domain = domain};
}

}  // namespace shadelab::twin::light_vector
