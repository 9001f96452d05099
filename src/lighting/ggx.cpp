// Lambert diffuse + GGX specular (height-correlated Smith, Schlick Fresnel) under the scene's
// lights, each seen as at its centre, plus constant ambient. GLSL twin: glsl/lighting/ggx.glsl.
#include <cmath>

#include "brdf/ggx_microfacet.h"
#include "core/conventions.h"
#include "lighting/brdf_under_lights.h"
#include "lighting/ggx_lights_reference.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ggx {

// Walter et al. 2007 (D), Heitz 2014 (V), Schlick 1994 (F); alpha = r^2 (Burley 2012); RTR 4th ed. §10.6 (ambient).
extern const char* const kFormula =
    "L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0), f = rho/pi + D(h) V(l, v) F(v.h), alpha = r^2";

// The BRDF: Lambert's rho/pi beside the GGX specular lobe of src/brdf/ggx_microfacet.h.
glm::vec3 ggxBrdf(glm::vec3 n, glm::vec3 v, glm::vec3 l, glm::vec3 albedo, glm::vec3 f0, float alpha) {
  return albedo / conv::kPi + shadelab::ggx::ggxSpecular(n, v, l, f0, alpha);
}

namespace {
struct Material {
  glm::vec3 albedo, f0, ambient;
  float roughness;
};
Material material(const ParamValues& p) {
  return {p.vec("albedo"), p.vec("specular"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"), p.real("roughness")};
}
}  // namespace

CpuShader cpuTwin(const ShadeInputs& in) {
  const Material m = material(in.params);
  const float alpha = shadelab::ggx::alphaFromRoughness(m.roughness);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    return sumOverLights(lights, s, m.ambient, [&](glm::vec3 l) { return ggxBrdf(s.normal, s.view, l, m.albedo, m.f0, alpha); });
  };
}

// Exact: the BRDF times the cosine over each light's visible part (lighting/ggx_lights_reference.h).
CpuShader reference(const ShadeInputs& in) {
  const Material m = material(in.params);
  return lambertGgxReference(in, m.albedo, m.f0, m.roughness, m.ambient);
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ggx",
      .family = "lighting",
      .question = kBrdfLightsQuestion,
      .summary = "Lambert + GGX specular (height-correlated Smith, Schlick) under the scene's lights (each at its centre), plus ambient",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = concat({{P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho"),
                 P::color("specular", {0.04f, 0.04f, 0.04f}, 0, 1, "", "F0, the specular reflectance at normal incidence (Schlick)"),
                 // Swept for the chart "BRDFs under area lights": the point-light error grows as the lobe sharpens.
                 P::real("roughness", 0.3f, 0.05, 1, "", "r, perceptual roughness (alpha = r^2; sharper when smaller)")
                     .sweepingMaterial({0.05f, 0.1f, 0.5f, 1.0f})},
                        ambientParams()}),
      .glsl = "lighting/ggx.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .domain = centreDomain};
}

}  // namespace shadelab::twin::ggx
