// A directional light: irradiance E on a surface facing it, from one direction (exact: the seed's
// view of it is the truth). GLSL twin: glsl/scene/lights/directional.glsl.
#include <cmath>

#include "scene/lights.h"

namespace shadelab {

glm::vec3 directionalCentreIrradiance(const Light& L, glm::vec3, glm::vec3, glm::vec3& l) {
  l = L.direction;
  return L.emission;
}

namespace {
double directionalExact(const Light& L, glm::dvec3, glm::dvec3 n) {
  return std::max(glm::dot(n, glm::normalize(glm::dvec3(L.direction))), 0.0);
}

glm::dvec3 directionalIntegrate(const Light& L, glm::dvec3, glm::dvec3 n, const GaussLegendre&, LightIntegrand f,
                                const void* ctx) {
  const glm::dvec3 l = glm::normalize(glm::dvec3(L.direction));
  return glm::dot(n, l) > 0.0 ? f(l, ctx) : glm::dvec3(0.0);
}
}  // namespace

namespace light_kinds {
const LightKindSpec& directional() {
  static const LightKindSpec k{
      .kind = LightKind::Directional,
      .name = "directional",
      .summary = "a direction: irradiance E on a surface facing it (the sun)",
      .sides = "parallel light arriving from direction",
      .strength = {"irradiance", "W/m^2", "E on a surface facing the light"},
      .params = {LightParam::direction("direction", &Light::direction, "towards the light")},
      .example = {.kind = LightKind::Directional, .position = {0, 0, 0}, .direction = glm::normalize(glm::vec3(0.4f, 1.0f, 0.3f)), .radius = 0.0f, .emission = glm::vec3(2.0f)},
      .glsl = "scene/lights/directional.glsl",
      .glslPrefix = "directional",
      .centreIrradiance = directionalCentreIrradiance,
      .exactIrradiance = directionalExact,
      .integrate = directionalIntegrate,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
