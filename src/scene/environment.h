// The environment: an equirectangular radiance map (see mapping/equirect.h), rotated about an
// axis (+Y unless given) and scaled by an exposure, with its GL-rule mip chain. GLSL twin:
// glsl/scene/environment.glsl.
#pragma once
#include <glm/glm.hpp>
#include <string>

#include "core/texture.h"

namespace shadelab {

struct Environment {
  std::string path;
  // What its radiance was made from: the file read (before any band limit; for one made in
  // memory, its name), and the band limit applied to it (scene/band_limit.h; order 0: none).
  std::string file;
  int shOrder = 0;
  std::string shWindow = "none";
  Texture2D map;              // RGB radiance, S repeats (azimuth), T clamps (poles)
  glm::mat3 envFromWorld{1};  // rotation taking world directions into the map's frame
  float rotationDeg = 0, exposureEV = 0;
  glm::vec3 rotationAxis{0, 1, 0};  // unit; the turn is rotationDeg about it (right-handed)
  // A band-limited environment's grid error (scene/band_limit.h): the relative RMSE of its
  // bilinear lookups against the exact band-limited radiance; 0 for a map as read.
  double gridError = 0;

  // Radiance from world direction dir; ddx, ddy are its changes to the next pixel (zero: LOD 0).
  glm::vec3 environmentRadiance(glm::vec3 dir, glm::vec3 ddx, glm::vec3 ddy) const;
};

// Reads an equirectangular map (2:1) and prepares it; throws Error naming the file otherwise.
// rotationDeg turns the environment about `axis` (default +Y; positive: counter-clockwise seen
// from the axis' tip, so from above for +Y); exposureEV scales its radiance by 2^EV. A zero or
// non-finite axis is an Error.
Environment loadEnvironment(const std::string& path, float rotationDeg, float exposureEV, glm::vec3 axis = {0, 1, 0});
// What a command hands a technique that reads no environment (EnvironmentUse) instead of
// opening the file: the smallest map, every texel NaN, so that a technique whose registry row
// wrongly says it reads none gives a non-finite value (an error) rather than a plausible one.
Environment placeholderEnvironment(const std::string& technique);
// The same from an image in memory (tests, analytic environments).
Environment makeEnvironment(Image img, float rotationDeg, float exposureEV, std::string name, glm::vec3 axis = {0, 1, 0});

}  // namespace shadelab
