// A point light: intensity I the same in every direction, E = I/d^2 cos(theta) (exact: it has no
// size, so the seed's view of it is the truth). GLSL twin: glsl/scene/lights/point.glsl.
#include <cmath>

#include "scene/lights.h"

namespace shadelab {

glm::vec3 pointCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  return d2 > 1e-20f ? L.emission / d2 : glm::vec3(0.0f);
}

namespace {
double pointExact(const Light& L, glm::dvec3 p, glm::dvec3 n) {
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  return d > 1e-10 ? std::max(glm::dot(n, toLight) / d, 0.0) / (d * d) : 0.0;
}

glm::dvec3 pointIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre&, LightIntegrand f, const void* ctx) {
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  if (d > 1e-10 && glm::dot(n, toLight) > 0.0) return f(toLight / d, ctx) / (d * d);
  return glm::dvec3(0.0);
}
}  // namespace

namespace {
// At a point light its 1/d^2 is unbounded (pointCentreIrradiance's test).
LightPlace pointPlace(const Light& L, glm::vec3 p) {
  const glm::vec3 d = L.position - p;
  return glm::dot(d, d) > 1e-20f ? LightPlace::Apart : LightPlace::AtPoint;
}
// The benchmarks' point light: at `centre`.
Light pointBuild(glm::vec3 centre, glm::vec3, float) {
  Light L;
  L.position = centre;
  return L;
}
}  // namespace

namespace light_kinds {
const LightKindSpec& point() {
  static const LightKindSpec k{
      .kind = LightKind::Point,
      .name = "point",
      .summary = "a point: intensity I in every direction, E = I/d^2 cos(theta)",
      .sides = "emits to every side",
      .strength = {"intensity", "W/sr", "I, the same in every direction"},
      .params = {LightParam::point("position", &Light::position, "where it is")},
      .example = {.kind = LightKind::Point, .position = {1.2f, 1.6f, 1.2f}, .direction = {0, 1, 0}, .radius = 0.0f, .emission = glm::vec3(4.0f)},
      .glsl = "scene/lights/point.glsl",
      .glslPrefix = "point",
      .centreIrradiance = pointCentreIrradiance,
      .exactIrradiance = pointExact,
      .integrate = pointIntegrate,
      .place = pointPlace,
      .build = pointBuild,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
