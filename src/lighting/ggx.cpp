// Lambert diffuse + GGX specular (height-correlated Smith, Schlick Fresnel) under the scene's
// lights, each seen as at its centre, plus constant ambient. GLSL twin: glsl/lighting/ggx.glsl.
#include <cmath>

#include "brdf/ggx.h"
#include "core/conventions.h"
#include "lighting/ggx_lights_reference.h"
#include "technique/technique.h"

namespace shadelab::twin::ggx {

// Walter et al. 2007 (D), Heitz 2014 (V), Schlick 1994 (F); alpha = r^2 (Burley 2012); RTR 4th ed. §10.6 (ambient).
extern const char* const kFormula =
    "L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0), f = rho/pi + D(h) V(l, v) F(v.h), alpha = r^2";

// The BRDF: Lambert's rho/pi beside the GGX specular lobe of src/brdf/ggx.h.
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
    glm::vec3 sum = m.ambient;
    for (const Light& L : lights) {
      glm::vec3 l;
      const glm::vec3 e = lightCentreIrradiance(L, s.position, s.normal, l);
      sum += ggxBrdf(s.normal, s.view, l, m.albedo, m.f0, alpha) * e * std::max(glm::dot(s.normal, l), 0.0f);
    }
    return sum;
  };
}

// Exact: the BRDF times the cosine over each light's visible part (lighting/ggx_lights_reference.h).
CpuShader reference(const ShadeInputs& in) {
  const Material m = material(in.params);
  return lambertGgxReference(in, m.albedo, m.f0, m.roughness, m.ambient);
}

}  // namespace shadelab::twin::ggx
