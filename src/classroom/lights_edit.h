// The lights the classroom app edits: TOML for them, saved into the config on request (only
// then: the panel's edits stay in the app until the user saves, and hot reload reads them back),
// and the move along an arc that shows where the seed formula breaks.
#pragma once
#include <string>
#include <vector>

#include "scene/lights.h"

namespace shadelab::classroom {

// [[lights]] tables as config/default.toml writes them: color in [0, 1] times the strength.
std::string lightsToml(const std::vector<Light>& lights);
// Replaces the config's [[lights]] tables (and a root `lights = ...`) by these, keeping every
// other line; written to a temporary file and renamed. Throws Error naming the file.
void saveLightsToConfig(const std::string& configPath, const std::vector<Light>& lights);

// A light's place seen from the point p with normal n: its angle from n (degrees) and distance.
struct ArcPlace {
  float thetaDeg = 0, distance = 0;
};
ArcPlace arcPlace(const Light& L, glm::vec3 p, glm::vec3 n);
// Moves L along its arc about p: the same distance and azimuth, theta + deltaDeg (kept in [0, 180]).
void moveOnArc(Light& L, glm::vec3 p, glm::vec3 n, float deltaDeg);

}  // namespace shadelab::classroom
