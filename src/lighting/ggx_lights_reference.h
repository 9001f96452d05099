// The reference of the GGX techniques under the scene's lights (ltc, representative-point): Lambert
// plus GGX (ggx.h: height-correlated Smith, Schlick; alpha = max(r^2, the LTC fit's least)) times
// the cosine, integrated over each light's visible part above the horizon (each kind's integrate,
// Gauss-Legendre of kReferenceOrder x quality nodes per piece and dimension). Not a technique.
#pragma once
#include <algorithm>
#include <vector>

#include "brdf/ggx.h"
#include "brdf/ltc.h"
#include "core/conventions.h"
#include "technique/technique.h"

namespace shadelab::twin {

inline CpuShader lambertGgxReference(const ShadeInputs& in, glm::vec3 albedo, glm::vec3 f0, float roughness, glm::vec3 ambient) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const GaussLegendre rule(kReferenceOrder * std::max(in.referenceQuality, 1));
  const double alpha = std::max(double(roughness) * roughness, ltc::kMinAlpha);
  struct Ctx {
    glm::dvec3 n, v, albedo, f0;
    double alpha;
  };
  return [=](const Surface& s) {
    const Ctx ctx{s.normal, s.view, albedo, f0, alpha};
    const LightIntegrand f = [](const glm::dvec3& w, const void* c) {
      const Ctx& x = *static_cast<const Ctx*>(c);
      const double nl = glm::dot(x.n, w);
      if (!(nl > 0.0)) return glm::dvec3(0.0);
      return (x.albedo / conv::kPiD + ggx::ggxSpecular(x.n, x.v, w, x.f0, x.alpha)) * nl;
    };
    return ambient + glm::vec3(integrateLights(lights, s.position, s.normal, rule, f, &ctx));
  };
}

}  // namespace shadelab::twin
