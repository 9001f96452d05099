// The branches of a technique a user can reach, generated from its registry row, so that a new
// parameter or technique is covered without editing a test: the defaults on every object, then
// (on the sphere) one parameter varied at a time from the defaults: each value of its sweep
// (ParamSpec::sweeping), every other option of a choice, the other value of a flag, every
// value of an integer with at most kEnumLikeValues values (an enumeration spelled as an integer:
// irradiance-map's method, ambient-reflectance's brdf), and both ends of a real's range (where
// clamps and limits act: a Phong exponent of 1, a wrap of -0.999). A technique lit by the scene's
// lights also meets the hard rig below at its defaults.
#pragma once
#include <string>
#include <vector>

#include "core/params.h"
#include "scene/lights.h"
#include "scene/scene.h"
#include "technique/technique.h"

namespace shadelab::test {

inline constexpr int kEnumLikeValues = 4;
inline constexpr ObjectKind kObjects[] = {ObjectKind::Sphere, ObjectKind::Plane, ObjectKind::Torus};

struct BranchCase {
  ParamValues params;
  ObjectKind object;
  std::string label;  // "defaults on torus", "sampling=box-mip", "hard lights"
  bool hardLights = false;
};

// Lights where the formulas reach their edge cases, around the unit sphere seen from +Z: a small
// sphere light 0.08 off the surface, one the surface cuts (points inside it), one half below the
// horizon, a zero-radius sphere, a point, a directional light from below the front, a disc below
// and a one-sided disc facing away (kMaxLights in all).
inline std::vector<Light> hardLightRig() {
  const glm::vec3 front = glm::normalize(glm::vec3(0.0f, 0.18f, 0.984f));
  return {
      {LightKind::Sphere, front * 1.08f, {0, 1, 0}, 0.05f, glm::vec3(40.0f, 30.0f, 20.0f)},
      {LightKind::Sphere, {0.6f, 0.2f, 0.85f}, {0, 1, 0}, 0.3f, glm::vec3(2.0f, 3.0f, 4.0f)},
      {LightKind::Sphere, {-1.3f, -0.2f, 0.6f}, {0, 1, 0}, 0.5f, glm::vec3(3.0f)},
      {LightKind::Sphere, {0.5f, -0.5f, 1.5f}, {0, 1, 0}, 0.0f, glm::vec3(5.0f)},
      {LightKind::Point, {-0.8f, 1.5f, 1.5f}, {0, 1, 0}, 0.0f, glm::vec3(3.0f, 2.0f, 1.0f)},
      {LightKind::Directional, {0, 0, 0}, glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f)), 0.0f, glm::vec3(0.5f)},
      {LightKind::Disc, {0.0f, -1.4f, 0.8f}, glm::normalize(glm::vec3(0.0f, 1.0f, 0.2f)), 0.4f, glm::vec3(3.0f)},
      {LightKind::Disc, {0.9f, 1.2f, 1.0f}, {0, 1, 0}, 0.4f, glm::vec3(6.0f)},
  };
}
static_assert(kMaxLights == 8, "hardLightRig() fills every light slot");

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
      std::string text = formatValue(p, v);
      if (text.size() >= 2 && text.front() == '"') text = text.substr(1, text.size() - 2);
      cases.push_back({values, ObjectKind::Sphere, p.name + "=" + text});
    }
  if (litByLights) cases.push_back({ParamValues(t.params), ObjectKind::Sphere, "hard lights", true});
  return cases;
}

}  // namespace shadelab::test
