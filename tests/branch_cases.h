// The branches of a technique a user can reach, generated from its registry row, so that a new
// parameter or technique is covered without editing a test: the defaults on every object, then
// (on the sphere) one parameter varied at a time from the defaults: each value of its sweep
// (ParamSpec::sweeping), every other option of a choice, the other value of a flag, every
// value of an integer with at most kEnumLikeValues values (an enumeration spelled as an integer:
// irradiance-map's method, ambient-reflectance's brdf), and both ends of a real's range (where
// clamps and limits act: a Phong exponent of 1, a wrap of -0.999). A technique lit by the scene's
// lights also meets the hard rig below at its defaults. A technique that shades none of the
// default rig's lights (rect and polygon only) meets the area rig below instead of it; one that
// names the tube among its kinds (a tube branch of its own) also meets caseTube() on every branch.
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/params.h"
#include "scene/lights.h"
#include "scene/scene.h"
#include "technique/technique.h"
#include "helpers.h"

namespace shadelab::test {

inline constexpr int kEnumLikeValues = 4;
inline constexpr ObjectKind kObjects[] = {ObjectKind::Sphere, ObjectKind::Plane, ObjectKind::Torus};

struct BranchCase {
  ParamValues params;
  ObjectKind object;
  std::string label;  // "defaults on torus", "sampling=box-mip", "hard lights"
  bool hardLights = false;
};

namespace rig_detail {
// A rect light of centre c and half edges u, v (lit on the side u x v), or a polygon light.
inline Light rect(glm::vec3 c, glm::vec3 u, glm::vec3 v, glm::vec3 radiance, bool twoSided = false) {
  Light L = exampleLight(LightKind::Rect);
  L.position = c, L.emission = radiance, L.twoSided = twoSided;
  test::setHalfEdges(L, u, v);
  deriveLight(L);
  return L;
}
inline Light tube(glm::vec3 a, glm::vec3 b, float radius, glm::vec3 radiance) {
  Light L = exampleLight(LightKind::Tube);
  L.vertices = {a, b}, L.radius = radius, L.emission = radiance;
  deriveLight(L);
  return L;
}
inline Light polygon(std::vector<glm::vec3> vertices, glm::vec3 radiance, bool twoSided = false) {
  Light L = exampleLight(LightKind::Polygon);
  L.vertices = std::move(vertices), L.emission = radiance, L.twoSided = twoSided;
  deriveLight(L);
  return L;
}
// The regular k-gon of circumradius r about c, counter-clockwise about u x v.
inline std::vector<glm::vec3> regular(glm::vec3 c, glm::vec3 u, glm::vec3 v, float r, int k) {
  std::vector<glm::vec3> out;
  for (int i = 0; i < k; ++i) {
    const float a = 6.2831853f * float(i) / float(k);
    out.push_back(c + r * (std::cos(a) * u + std::sin(a) * v));
  }
  return out;
}
}  // namespace rig_detail

// For the techniques that shade none of defaultLightRig()'s kinds: a rect above the sphere and
// the plane (facing down), and a pentagon standing in the plane (y = -1) at the side of the
// sphere, facing it: the plane's horizon cuts it, the sphere's terminator straddles it.
inline std::vector<Light> areaLightRig() {
  using namespace rig_detail;
  return {rect({0.3f, 1.2f, 0.6f}, {0.5f, 0, 0}, {0, 0, 0.3f}, {6.0f, 5.0f, 4.0f}),
          polygon(regular({-1.3f, -0.9f, -0.2f}, {0, 1, 0}, {0, 0, 1}, 0.5f, 5), {3.0f, 4.0f, 5.0f})};
}

// A tube across above the objects and behind the sphere, so that its reflection lies on the plane
// seen from the test camera and on the sphere's upper half.
inline Light caseTube() { return rig_detail::tube({-0.8f, 1.4f, -0.3f}, {0.7f, 1.2f, -0.7f}, 0.08f, {5.0f, 4.5f, 4.0f}); }

// Lights where the formulas reach their edge cases, around the unit sphere seen from +Z: a small
// sphere light 0.08 off the surface, one the surface cuts (points inside it), one half below the
// horizon, a zero-radius sphere, a point, a directional light from below the front, a disc below
// and a one-sided disc facing away (kMaxLights in all, what a technique of every kind meets);
// then rect and polygon lights: a rect 1 mm above the surface, a pentagon the terminator
// straddles, a 2 cm square 0.6 m off, a 20 m square 1 km away, a two-sided triangle seen from
// its back, a one-sided rect facing away, and a two-sided rect edge-on to the points at y = 0.3;
// then tubes: a thin one across the front, 0.1 off at its ends, that the surface cuts at its middle; one
// half below the horizon of the points on the left, one whose ends meet (a sphere), and one
// pointing at the front (points near its axis see its body end-on).
inline std::vector<Light> hardLightRig() {
  using namespace rig_detail;
  const glm::vec3 front = glm::normalize(glm::vec3(0.0f, 0.18f, 0.984f));
  const glm::vec3 q = glm::normalize(glm::vec3(0.35f, 0.45f, 0.82f));  // the 1 mm rect's foot on the sphere
  const glm::vec3 qu = glm::normalize(glm::cross(glm::vec3(0, 1, 0), q)), qv = glm::cross(q, qu);
  const glm::vec3 tiny = glm::vec3(-0.75f, 0.55f, 1.35f), far = 1000.0f * glm::normalize(glm::vec3(-0.3f, 0.5f, 0.8f));
  const glm::vec3 tu = glm::normalize(glm::cross(tiny, glm::vec3(0, 1, 0))), tv = glm::cross(tu, glm::normalize(tiny));
  const glm::vec3 fu = glm::normalize(glm::cross(far, glm::vec3(0, 1, 0))), fv = glm::cross(fu, glm::normalize(far));
  return {
      {LightKind::Sphere, front * 1.08f, {0, 1, 0}, 0.05f, glm::vec3(40.0f, 30.0f, 20.0f)},
      {LightKind::Sphere, {0.6f, 0.2f, 0.85f}, {0, 1, 0}, 0.3f, glm::vec3(2.0f, 3.0f, 4.0f)},
      {LightKind::Sphere, {-1.3f, -0.2f, 0.6f}, {0, 1, 0}, 0.5f, glm::vec3(3.0f)},
      {LightKind::Sphere, {0.5f, -0.5f, 1.5f}, {0, 1, 0}, 0.0f, glm::vec3(5.0f)},
      {LightKind::Point, {-0.8f, 1.5f, 1.5f}, {0, 1, 0}, 0.0f, glm::vec3(3.0f, 2.0f, 1.0f)},
      {LightKind::Directional, {0, 0, 0}, glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f)), 0.0f, glm::vec3(0.5f)},
      {LightKind::Disc, {0.0f, -1.4f, 0.8f}, glm::normalize(glm::vec3(0.0f, 1.0f, 0.2f)), 0.4f, glm::vec3(3.0f)},
      {LightKind::Disc, {0.9f, 1.2f, 1.0f}, {0, 1, 0}, 0.4f, glm::vec3(6.0f)},
      rect(1.001f * q, 0.12f * qv, 0.08f * qu, {8.0f, 7.0f, 6.0f}),  // qv x qu = -q: facing the sphere
      polygon(regular({1.25f, -0.2f, 0.5f}, {0, 0, 1}, {0, 1, 0}, 0.5f, 5), {5.0f, 5.0f, 5.0f}),  // facing -x
      rect(tiny, 0.01f * tu, 0.01f * tv, glm::vec3(3000.0f)),  // tu x tv: towards the sphere
      rect(far, 10.0f * fu, 10.0f * fv, glm::vec3(3000.0f, 2500.0f, 2000.0f)),
      polygon({{-0.3f, -0.6f, 1.3f}, {0.3f, -0.6f, 1.3f}, {0.0f, -0.1f, 1.3f}}, {2.0f, 3.0f, 4.0f}, true),  // facing +z
      rect({0.0f, 1.6f, 0.0f}, {0, 0, 0.4f}, {0.4f, 0, 0}, glm::vec3(9.0f)),  // facing up, away
      rect({0.0f, 0.3f, 1.6f}, {0.4f, 0, 0}, {0, 0, 0.3f}, glm::vec3(4.0f), true),
      tube(1.1f * glm::normalize(glm::vec3(-0.5f, 0.2f, 0.85f)), 1.1f * glm::normalize(glm::vec3(0.2f, 0.6f, 0.78f)), 0.03f,
           {20.0f, 18.0f, 16.0f}),
      tube({-1.3f, -0.6f, 0.2f}, {-1.0f, 0.3f, 0.9f}, 0.1f, {3.0f, 4.0f, 5.0f}),
      tube({0.9f, 0.9f, 0.9f}, {0.9f, 0.9f, 0.9f}, 0.2f, {4.0f, 3.0f, 2.0f}),
      tube({0.02f, 0.05f, 1.25f}, {0.1f, 0.25f, 2.2f}, 0.06f, {6.0f, 6.0f, 6.0f}),
  };
}
static_assert(kMaxLights == 8, "hardLightRig()'s first lights fill every light slot");

// The lights t shades of a rig, at most kMaxLights (the first).
inline std::vector<Light> shadedOf(const Technique& t, const std::vector<Light>& rig) {
  std::vector<Light> out = t.lights.filter(rig);
  if (out.size() > size_t(kMaxLights)) out.resize(size_t(kMaxLights));
  return out;
}
// The lights of t's branch cases: defaultLightRig(), or areaLightRig() when t shades none of it;
// and caseTube() when t names the tube kind (neither rig has one).
inline std::vector<Light> caseLights(const Technique& t) {
  std::vector<Light> out = t.lights.filter(defaultLightRig()).empty() ? areaLightRig() : defaultLightRig();
  if (!t.lights.kinds.empty() && t.lights.shades(LightKind::Tube)) out.push_back(caseTube());
  return out;
}

// The values other than the default that p's branches take.
inline std::vector<ParamValue> branchValues(const ParamSpec& p) {
  std::vector<ParamValue> out;
  auto add = [&](const ParamValue& v) {
    if (v == p.def) return;
    for (const ParamValue& o : out)
      if (o == v) return;
    out.push_back(v);
  };
  for (const ParamValue& v : p.sweep) add(v);
  if (p.type == ParamType::Choice)
    for (int i = 0; i < int(p.choices.size()); ++i) add(i);
  if (p.type == ParamType::Bool) add(!std::get<bool>(p.def));
  if (p.type == ParamType::Int && p.max - p.min < kEnumLikeValues)
    for (int i = int(p.min); i <= int(p.max); ++i) add(i);
  if (p.type == ParamType::Float) {
    add(float(p.min));
    add(float(p.max));
  }
  return out;
}

// litByLights: the technique reads the scene's lights (its shader declares u_lightCount).
inline std::vector<BranchCase> branchCases(const Technique& t, bool litByLights = false) {
  std::vector<BranchCase> cases;
  for (ObjectKind k : kObjects)
    cases.push_back({ParamValues(t.params), k, std::string("defaults on ") + objectKindName(k)});
  for (const ParamSpec& p : t.params)
    for (const ParamValue& v : branchValues(p)) {
      ParamValues values(t.params);
      values.set(p.name, v);
      // A sweep value's companions (ParamSpec::sweepWith), as the bench sets them.
      for (const ParamValue& swept : p.sweep)
        if (formatValue(p, swept) == formatValue(p, v))
          for (const auto& [name, w] : p.sweepWith) values.set(name, w);
      std::string text = formatValue(p, v);
      if (text.size() >= 2 && text.front() == '"') text = text.substr(1, text.size() - 2);
      cases.push_back({values, ObjectKind::Sphere, p.name + "=" + text});
    }
  if (litByLights) cases.push_back({ParamValues(t.params), ObjectKind::Sphere, "hard lights", true});
  return cases;
}

}  // namespace shadelab::test
