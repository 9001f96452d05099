// Normalised Blinn-Phong (diffuse + specular lobe) under the scene's lights, each seen as at its
// centre, plus constant ambient. GLSL twin: glsl/lighting/blinn_phong.glsl.
#include <cmath>

#include "core/conventions.h"
#include "technique/technique.h"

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
  return albedo / S(conv::kPi) + specular * ((exponent + S(8)) / (S(8) * S(conv::kPi))) * std::pow(nh, exponent);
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
      sum += blinnPhongBrdf(s.normal, s.view, l, m.albedo, m.specular, m.exponent) * e * std::max(glm::dot(s.normal, l), 0.0f);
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
      return blinnPhongBrdf(x.n, x.v, w, x.albedo, x.specular, x.exponent) * std::max(glm::dot(x.n, w), 0.0);
    };
    return m.ambient + glm::vec3(integrateLights(lights, s.position, s.normal, rule, f, &ctx));
  };
}

}  // namespace shadelab::twin::blinn_phong
