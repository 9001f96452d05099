#include "scene/environment.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "mapping/equirect.h"

namespace shadelab {

glm::vec3 Environment::environmentRadiance(glm::vec3 dir, glm::vec3 ddx, glm::vec3 ddy) const {
  const glm::vec3 d = envFromWorld * dir;
  const glm::vec2 uvdx = equirect::equirectUvDifferential(d, envFromWorld * ddx);
  const glm::vec2 uvdy = equirect::equirectUvDifferential(d, envFromWorld * ddy);
  const float lod = lodFromUvDerivatives(uvdx, uvdy, glm::vec2(map.width(), map.height()), map.maxLevel());
  return map.sampleLod(equirect::equirectDirToUv(d), lod);
}

Environment makeEnvironment(Image img, float rotationDeg, float exposureEV, std::string name) {
  if (img.width != 2 * img.height)
    throw Error(name + ": an equirectangular map must be twice as wide as high, this one is " +
                std::to_string(img.width) + "x" + std::to_string(img.height));
  const float scale = std::exp2(exposureEV);
  if (scale != 1.0f)
    for (glm::vec3& p : img.pixels) p *= scale;
  Environment env;
  env.path = std::move(name);
  env.rotationDeg = rotationDeg;
  env.exposureEV = exposureEV;
  // World -> map is the inverse of turning the environment by +rotation about +Y.
  env.envFromWorld = glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(-rotationDeg), glm::vec3(0, 1, 0)));
  env.map = Texture2D::fromImage(std::move(img), Wrap::Repeat, Wrap::ClampToEdge, true);
  return env;
}

Environment loadEnvironment(const std::string& path, float rotationDeg, float exposureEV) {
  return makeEnvironment(readImage(path), rotationDeg, exposureEV, path);
}

}  // namespace shadelab
