// A spot light: a point light of intensity I inside a cone about its axis and dark outside it,
// E = I/d^2 cos(theta) where the direction from the light to p lies within the cone's half angle
// of the axis (pbrt-v4's SpotLight with no falloff band: a hard edge). Exact, as a point light
// is. GLSL twin: glsl/scene/lights/spot.glsl.
#include <cmath>

#include "scene/lights.h"

namespace shadelab {

namespace {
constexpr int kCone = 0;  // its own state (Light::own): the cone's half angle, degrees

// Whether `away` (from the light, not normalised) lies within the cone: the same float test as
// the GLSL twin's.
bool spotInCone(const Light& L, glm::vec3 away) {
  return glm::dot(away, L.direction) >= std::cos(glm::radians(L.own[kCone])) * glm::length(away);
}
}  // namespace

glm::vec3 spotCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  return d2 > 1e-20f && spotInCone(L, -toLight) ? L.emission / d2 : glm::vec3(0.0f);
}

namespace {
bool spotInConeD(const Light& L, glm::dvec3 away) {
  return glm::dot(away, glm::dvec3(L.direction)) >= std::cos(glm::radians(double(L.own[kCone]))) * glm::length(away);
}

double spotExact(const Light& L, glm::dvec3 p, glm::dvec3 n) {
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  return d > 1e-10 && spotInConeD(L, -toLight) ? std::max(glm::dot(n, toLight) / d, 0.0) / (d * d) : 0.0;
}

glm::dvec3 spotIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre&, LightIntegrand f, const void* ctx) {
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  if (d > 1e-10 && glm::dot(n, toLight) > 0.0 && spotInConeD(L, -toLight)) return f(toLight / d, ctx) / (d * d);
  return glm::dvec3(0.0);
}

LightPlace spotPlace(const Light& L, glm::vec3 p) {
  const glm::vec3 d = L.position - p;
  return glm::dot(d, d) > 1e-20f ? LightPlace::Apart : LightPlace::AtPoint;  // spotCentreIrradiance's test
}
}  // namespace

namespace light_kinds {
const LightKindSpec& spot() {
  static const LightKindSpec k{
      .kind = LightKind::Spot,
      .name = "spot",
      .summary = "a point lighting a cone: intensity I within its half angle of the axis, none outside",
      .sides = "emits within its cone",
      .strength = {"intensity", "W/sr", "I, the same in every direction inside the cone"},
      .params = {LightParam::point("position", &Light::position, "where it is"),
                 LightParam::direction("direction", &Light::direction, "the cone's axis, from the light"),
                 LightParam::angle("cone", LightParam::Own{kCone}, 1, 89, "the cone's half angle")},
      .example = {.kind = LightKind::Spot,
                  .position = {-1.0f, 2.2f, 1.4f},
                  .direction = glm::normalize(glm::vec3(0.4f, -1.0f, -0.5f)),
                  .emission = glm::vec3(6.0f),
                  .own = {/* cone */ 50.0f}},
      .glsl = "scene/lights/spot.glsl",
      .glslPrefix = "spot",
      .centreIrradiance = spotCentreIrradiance,
      .exactIrradiance = spotExact,
      .integrate = spotIntegrate,
      .place = spotPlace,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
