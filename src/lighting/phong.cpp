// Normalised Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. GLSL twin: glsl/lighting/phong.glsl.
#include <cmath>

#include "core/conventions.h"
#include "technique/technique.h"

namespace shadelab::twin::phong {

// RTR 3rd ed. §7.6 (normalised Phong), RTR 4th ed. §10.6 (ambient).
extern const char* const kFormula =
    "L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0), f = rho/pi + rho_s (s + 2)/(2 pi) max(r.l, 0)^s, r = 2(n.v)n - v";

// Phong 1975, normalised as in Lewis 1994 (RTR 3rd ed. §7.6): at normal incidence the lobe reflects rho_s.
template <class V, class S>
V phongBrdf(V n, V v, V l, V albedo, V specular, S exponent) {
  const V r = S(2) * glm::dot(n, v) * n - v;
  return albedo / S(conv::kPi) + specular * ((exponent + S(2)) / (S(2) * S(conv::kPi))) *
                                     std::pow(std::max(glm::dot(r, l), S(0)), exponent);
}

namespace {
struct Material {
  glm::vec3 albedo, specular, ambient;
  float exponent;
};
Material material(const ParamValues& p) {
  return {p.vec("albedo"), p.vec("specular"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"), p.real("exponent")};
}
struct RefContext {
  glm::dvec3 n, v, albedo, specular;
  double exponent;
};
}  // namespace

CpuShader cpuTwin(const ShadeInputs& in) {
  const Material m = material(in.params);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum = m.ambient;
    for (const Light& L : lights) {
      glm::vec3 l;
      const glm::vec3 e = lightCentreIrradiance(L, s.position, s.normal, l);
      sum += phongBrdf(s.normal, s.view, l, m.albedo, m.specular, m.exponent) * e * std::max(glm::dot(s.normal, l), 0.0f);
    }
    return sum;
  };
}

// Exact: the BRDF times the cosine integrated over each light's visible solid angle.
CpuShader reference(const ShadeInputs& in) {
  const Material m = material(in.params);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const GaussLegendre rule(kReferenceOrder);
  return [=](const Surface& s) {
    const RefContext ctx{s.normal, s.view, m.albedo, m.specular, m.exponent};
    const LightIntegrand f = [](const glm::dvec3& w, const void* c) {
      const RefContext& x = *static_cast<const RefContext*>(c);
      return phongBrdf(x.n, x.v, w, x.albedo, x.specular, x.exponent) * std::max(glm::dot(x.n, w), 0.0);
    };
    return m.ambient + glm::vec3(integrateLights(lights, s.position, s.normal, rule, f, &ctx));
  };
}

}  // namespace shadelab::twin::phong
