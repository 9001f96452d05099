// A rectangle light of constant radiance L: centre c and half-edge vectors u, v, lit on the side
// u x v points to (or both). Its corners c -+ u -+ v make it a polygon of four vertices, so its
// twins are the polygon's (scene/lights/polygon.h). GLSL twin: glsl/scene/lights/rect.glsl.
#include <cmath>

#include "scene/lights/polygon.h"

namespace shadelab {

namespace {
// Its own state: the half edges, in Light::own (LightParam::Own).
constexpr int kHalfU = 0, kHalfV = 3;

// The corners, counter-clockwise seen from the lit side: (v1 - v0) x (v2 - v0) = 4 u x v.
void deriveRect(Light& L) {
  const glm::vec3 c = L.position, u = ownVec3(L, kHalfU), v = ownVec3(L, kHalfV);
  L.vertices = {c - u - v, c + u - v, c + u + v, c - u + v};
  derivePolygonGeometry(L);
  L.position = c;  // the centre as given (the corners' centroid, without its rounding)
}

std::string rectCheck(const Light& L) {
  const glm::dvec3 hu(ownVec3(L, kHalfU)), hv(ownVec3(L, kHalfV));
  const double u = glm::length(hu), v = glm::length(hv);
  const double c = glm::dot(hu, hv) / (u * v);
  if (!(std::abs(c) < 1e-3))
    return "half_u and half_v must be perpendicular (cosine " + std::to_string(c) +
           "); a parallelogram is a polygon light: kind = \"polygon\"";
  return "";
}

// The benchmarks' rect: 0.9 m x 0.4 m, its long edge level, lit towards `facing`.
Light rectBuild(glm::vec3 centre, glm::vec3 facing, float) {
  Light L;
  L.position = centre;
  const glm::vec3 n = glm::normalize(facing - centre), u = levelAcross(n);
  setOwnVec3(L, kHalfU, 0.45f * u);
  setOwnVec3(L, kHalfV, 0.2f * glm::cross(n, u));  // half_u x half_v along n
  L.direction = n;
  return L;
}
}  // namespace

glm::vec3 rectCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  return polygonCentreIrradiance(L, p, n, l);
}
bool rectIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) {
  return polygonIntersect(L, ro, rd, t, radiance);
}

namespace light_kinds {
const LightKindSpec& rect() {
  static const LightKindSpec k{
      .kind = LightKind::Rect,
      .name = "rect",
      .summary = "a rectangle of constant radiance L (centre, half edges), lit on the side half_u x half_v points to",
      .strength = {"radiance", "W/(m^2 sr)", "L, constant over the lit side"},
      .params = {LightParam::point("position", &Light::position, "its centre"),
                 LightParam::vector("half_u", LightParam::Own{kHalfU}, 1e-4, 1e3, "half of one edge, from the centre"),
                 LightParam::vector("half_v", LightParam::Own{kHalfV}, 1e-4, 1e3, "half of the other edge, perpendicular to half_u"),
                 LightParam::flagParam("two_sided", &Light::twoSided, "lit on both sides")},
      .derived = {LightParam::points("corners", 4, 4, "centre -+ half_u -+ half_v, counter-clockwise seen from the lit side"),
                  LightParam::direction("normal", &Light::direction, "the lit side's normal, along half_u x half_v")},
      .example = {.kind = LightKind::Rect,
                  .position = {-0.9f, 2.0f, 0.4f},
                  .emission = glm::vec3(6.0f),
                  .own = {/* half_u */ 0.5f, 0.0f, 0.0f, /* half_v */ 0.0f, 0.0f, 0.3f}},
      .glsl = "scene/lights/rect.glsl",
      .glslPrefix = "rect",
      .derive = deriveRect,
      .check = rectCheck,
      .centreIrradiance = rectCentreIrradiance,
      .exactIrradiance = polygonLightIrradiance,
      .intersect = rectIntersect,
      .integrate = polygonIntegrate,
      .arc = polygonArc,
      .place = planarLightPlace,
      .build = rectBuild,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
