// The environment: an equirectangular radiance map (see mapping/equirect.h), rotated about +Y
// and scaled by an exposure, with its GL-rule mip chain. GLSL twin: glsl/scene/environment.glsl.
#pragma once
#include <glm/glm.hpp>
#include <string>

#include "core/texture.h"

namespace shadelab {

struct Environment {
  std::string path;
  Texture2D map;              // RGB radiance, S repeats (azimuth), T clamps (poles)
  glm::mat3 envFromWorld{1};  // rotation taking world directions into the map's frame
  float rotationDeg = 0, exposureEV = 0;

  // Radiance from world direction dir; ddx, ddy are its changes to the next pixel (zero: LOD 0).
  glm::vec3 environmentRadiance(glm::vec3 dir, glm::vec3 ddx, glm::vec3 ddy) const;
};

// Reads an equirectangular map (2:1) and prepares it; throws Error naming the file otherwise.
// rotationDeg turns the environment about +Y (positive: counter-clockwise seen from above);
// exposureEV scales its radiance by 2^EV.
Environment loadEnvironment(const std::string& path, float rotationDeg, float exposureEV);
// What a command hands a technique that reads no environment (EnvironmentUse) instead of
// opening the file: the smallest map, every texel NaN, so that a technique whose registry row
// wrongly says it reads none gives a non-finite value (an error) rather than a plausible one.
Environment placeholderEnvironment(const std::string& technique);
// The same from an image in memory (tests, analytic environments).
Environment makeEnvironment(Image img, float rotationDeg, float exposureEV, std::string name);

}  // namespace shadelab
