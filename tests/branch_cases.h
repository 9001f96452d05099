// The branches of a technique a user can reach, generated from its registry row, so that a new
// parameter or technique is covered without editing a test: the defaults on every object, then
// (on the sphere) one parameter varied at a time from the defaults: each value of its sweep
// (ParamSpec::sweeping), every other option of a choice, the other value of a flag, and every
// value of an integer with at most kEnumLikeValues values (an enumeration spelled as an integer:
// irradiance-map's method, ambient-reflectance's brdf).
#pragma once
#include <string>
#include <vector>

#include "core/params.h"
#include "scene/scene.h"
#include "technique/technique.h"

namespace shadelab::test {

inline constexpr int kEnumLikeValues = 4;
inline constexpr ObjectKind kObjects[] = {ObjectKind::Sphere, ObjectKind::Plane, ObjectKind::Torus};

struct BranchCase {
  ParamValues params;
  ObjectKind object;
  std::string label;  // "defaults on torus", "sampling=box-mip"
};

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
  return out;
}

inline std::vector<BranchCase> branchCases(const Technique& t) {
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
  return cases;
}

}  // namespace shadelab::test
