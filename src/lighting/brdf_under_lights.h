// What the techniques under the scene's lights share: the irradiance reference (integrated over
// each light's visible solid angle), the sum over the lights each seen at its centre (phong,
// blinn-phong, ggx), and for phong and blinn-phong a lobe seen so for the twin and integrated the
// same way for the reference (RTR 4th ed. §10.6 for the ambient term). Not a technique.
#pragma once
#include <cmath>
#include <type_traits>
#include <vector>

#include "technique/technique.h"

namespace shadelab::twin {

namespace brdf_detail {
struct Material {
  glm::vec3 albedo, specular, ambient;
  float exponent;
};
inline Material material(const ParamValues& p) {
  return {p.vec("albedo"), p.vec("specular"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"), p.real("exponent")};
}
struct RefContext {
  glm::dvec3 n, v, albedo, specular;
  double exponent;
};
}  // namespace brdf_detail

// x^s for a lobe: in double (the references) by squaring where s is a whole number up to 4096
// (at most 24 products, within about 1e-13 relative of std::pow in a fraction of its time: std::pow
// was 40% of blinn-phong's reference), else std::pow; in float (the twins) std::pow, as their GLSL.
template <class S>
S lobePower(S x, S s) {
  if constexpr (std::is_same_v<S, double>) {
    if (s >= 0.0 && s <= 4096.0 && s == std::floor(s)) {
      double r = 1.0, b = x;
      for (unsigned k = unsigned(s); k != 0; k >>= 1, b *= b)
        if (k & 1u) r *= b;
      return r;
    }
  }
  return std::pow(x, s);
}

// The reference of every irradiance technique under the lights it shades (Technique::lights):
// E integrated over each light's visible solid angle.
inline CpuShader lightIrradianceReference(const ShadeInputs& in) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const GaussLegendre rule(kReferenceOrder * std::max(in.referenceQuality, 1));
  return [=](const Surface& s) { return glm::vec3(referenceIrradiance(lights, s.position, s.normal, rule)); };
}

// ambient + sum_k f(l_k) E_k max(n.l_k, 0) over the lights, each seen at its centre, with f(l)
// the BRDF at s towards l. Twin of sumOverLights() in glsl/lighting/brdf_under_lights.glsl.
template <class Brdf>
glm::vec3 sumOverLights(const std::vector<Light>& lights, const Surface& s, glm::vec3 ambient, Brdf&& f) {
  glm::vec3 sum = ambient;
  for (const Light& L : lights) {
    glm::vec3 l;
    const glm::vec3 e = lightCentreIrradiance(L, s.position, s.normal, l);
    sum += f(l) * e * std::max(glm::dot(s.normal, l), 0.0f);
  }
  return sum;
}

// lobe: a captureless generic lambda (n, v, l, albedo, specular, exponent) -> the BRDF f(l, v),
// called in float (twin) and double (reference).
template <class Lobe>
CpuShader brdfUnderLights(const ShadeInputs& in, Lobe lobe) {
  const brdf_detail::Material m = brdf_detail::material(in.params);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    return sumOverLights(lights, s, m.ambient, [&](glm::vec3 l) { return lobe(s.normal, s.view, l, m.albedo, m.specular, m.exponent); });
  };
}

// Exact: the BRDF times the cosine integrated over each light's visible solid angle.
template <class Lobe>
CpuShader brdfUnderLightsReference(const ShadeInputs& in, Lobe) {
  const brdf_detail::Material m = brdf_detail::material(in.params);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const GaussLegendre rule(kReferenceOrder * std::max(in.referenceQuality, 1));
  return [=](const Surface& s) {
    const brdf_detail::RefContext ctx{s.normal, s.view, m.albedo, m.specular, m.exponent};
    const LightIntegrand f = [](const glm::dvec3& w, const void* c) {
      const brdf_detail::RefContext& x = *static_cast<const brdf_detail::RefContext*>(c);
      return Lobe{}(x.n, x.v, w, x.albedo, x.specular, x.exponent) * std::max(glm::dot(x.n, w), 0.0);
    };
    return m.ambient + glm::vec3(integrateLights(lights, s.position, s.normal, rule, f, &ctx));
  };
}

}  // namespace shadelab::twin
