// The reference of the GGX techniques under the scene's lights (ggx, ltc, representative-point):
// Lambert plus GGX (ggx_microfacet.h: height-correlated Smith, Schlick; alpha = max(r^2, the LTC fit's
// least)) times the cosine over each light's visible part above the horizon, the specular about
// the lobe's peak so that a sharp lobe is resolved (lighting/area_reference.h). Not a technique.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "brdf/ltc_table.h"
#include "lighting/area_reference.h"
#include "technique/technique.h"

namespace shadelab::twin {

inline CpuShader lambertGgxReference(const ShadeInputs& in, glm::vec3 albedo, glm::vec3 f0, float roughness, glm::vec3 ambient) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  const double r = std::sqrt(std::max(double(roughness) * roughness, ltc::kMinAlpha));
  const GgxMaterial m{glm::dvec3(albedo), glm::dvec3(f0), r};
  const auto rules = std::make_shared<const GgxReferenceRules>(in.referenceQuality);
  return [=](const Surface& s) {
    return ambient + glm::vec3(ggxUnderLightsReference(lights, s.position, s.normal, s.view, m, *rules));
  };
}

}  // namespace shadelab::twin
