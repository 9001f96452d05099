// What compare and eval print of a technique outside its domain (technique.h: DomainCase).
#pragma once
#include <nlohmann/json.hpp>

#include <vector>

#include "scene/lights.h"
#include "technique/technique.h"

namespace shadelab::cli {

inline nlohmann::ordered_json vec3Json(glm::vec3 v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); }

// A technique outside its domain (technique.h: DomainCase) at light `light` of the scene's, as
// eval and compare report it: "returns" is "limit" (the defined limit) or "method" (its own value).
inline nlohmann::ordered_json domainJson(const DomainCase& c, int light, const std::vector<Light>& lights) {
  return {{"case", c.id}, {"light", light}, {"kind", lightKindName(lights[size_t(light)].kind)},
          {"returns", c.limit ? "limit" : "method"}, {"reason", c.reason}};
}

}  // namespace shadelab::cli
