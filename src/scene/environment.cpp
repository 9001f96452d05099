#include "scene/environment.h"

#include <cmath>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "mapping/equirect.h"

namespace shadelab {

glm::vec3 Environment::environmentRadiance(glm::vec3 dir, glm::vec3 ddx, glm::vec3 ddy) const {
  const glm::vec3 d = envFromWorld * dir;
  const glm::vec2 uvdx = mapping::equirectUvDifferential(d, envFromWorld * ddx);
  const glm::vec2 uvdy = mapping::equirectUvDifferential(d, envFromWorld * ddy);
  const float lod = lodFromUvDerivatives(uvdx, uvdy, glm::vec2(map.width(), map.height()), map.maxLevel());
  return map.sampleLod(mapping::equirectDirToUv(d), lod);
}

Environment makeEnvironment(Image img, float rotationDeg, float exposureEV, std::string name, glm::vec3 axis) {
  if (img.width != 2 * img.height)
    throw Error(name + ": an equirectangular map must be twice as wide as high, this one is " +
                std::to_string(img.width) + "x" + std::to_string(img.height));
  // A row per hemisphere and a mip chain need a few texels (2x1 left the upper half empty).
  if (img.width < limits::kMinEnvWidth || img.height < limits::kMinEnvHeight)
    throw Error(name + ": an environment map must be at least " + std::to_string(limits::kMinEnvWidth) + "x" +
                std::to_string(limits::kMinEnvHeight) + ", this one is " + std::to_string(img.width) + "x" + std::to_string(img.height));
  limits::number(name + ": rotation", rotationDeg, -360, 360, "degrees");
  limits::number(name + ": exposure", exposureEV, -30, 30, "EV");
  const float axisLength = glm::length(axis);
  if (!std::isfinite(axisLength) || !(axisLength > 1e-6f))
    throw Error(name + ": the rotation axis must be a non-zero finite vector");
  const float scale = std::exp2(exposureEV);
  // The texel limit holds after exposure too, and no texel turns subnormal (image.h: sanitize).
  if (scale != 1.0f)
    for (glm::vec3& p : img.pixels) {
      p = glm::min(p * scale, glm::vec3(limits::kMaxTexel));
      for (int c = 0; c < 3; ++c)
        if (p[c] < std::numeric_limits<float>::min()) p[c] = 0.0f;
    }
  Environment env;
  env.file = name;
  env.path = std::move(name);
  env.rotationDeg = rotationDeg;
  env.exposureEV = exposureEV;
  env.rotationAxis = axis / axisLength;
  // World -> map is the inverse of turning the environment by +rotation about the axis.
  env.envFromWorld = glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(-rotationDeg), env.rotationAxis));
  env.map = Texture2D::fromImage(std::move(img), Wrap::Repeat, Wrap::ClampToEdge, true);
  return env;
}

Environment placeholderEnvironment(const std::string& technique) {
  Image img(limits::kMinEnvWidth, limits::kMinEnvHeight);
  for (glm::vec3& p : img.pixels) p = glm::vec3(std::numeric_limits<float>::quiet_NaN());
  return makeEnvironment(std::move(img), 0.0f, 0.0f, "(no environment: " + technique + " reads none)");
}

Environment loadEnvironment(const std::string& path, float rotationDeg, float exposureEV, glm::vec3 axis) {
  return makeEnvironment(readImage(path), rotationDeg, exposureEV, path, axis);
}

}  // namespace shadelab
