#include "mapping/isocube.h"

#include <cmath>

#include "mapping/cubemap.h"
#include "core/conventions.h"

namespace shadelab::mapping {

static constexpr double kPi = conv::kPiD;

glm::vec2 isocubeWarp(glm::vec2 p) {
  const double x = p.x, y = p.y;
  const double X = std::atan(x / std::sqrt(2.0 + x * x)) / (kPi / 6.0);
  const double Y = y * std::sqrt(2.0 + x * x) / std::sqrt(1.0 + x * x + y * y);
  return {float(X), float(Y)};
}

glm::vec2 isocubeUnwarp(glm::vec2 w) {
  const double T = std::tan(double(w.x) * kPi / 6.0);
  const double x = T * std::sqrt(2.0 / (1.0 - T * T));
  const double Y = w.y;
  const double y = Y * std::sqrt((1.0 + x * x) / (2.0 + x * x - Y * Y));
  return {float(x), float(y)};
}

glm::vec3 isocubeWarpDir(glm::vec3 d) {
  const FaceCoord f = cubeDirToFace(d);
  const glm::vec2 w = isocubeWarp(2.0f * f.st - 1.0f);
  return glm::normalize(cubeFaceToDir(f.face, w.x, w.y));
}

glm::vec3 isocubeUnwarpDir(glm::vec3 wd) {
  const FaceCoord f = cubeDirToFace(wd);
  const glm::vec2 p = isocubeUnwarp(2.0f * f.st - 1.0f);
  return glm::normalize(cubeFaceToDir(f.face, p.x, p.y));
}

double isocubeTexelSolidAngle(int, int, int n) { return 4.0 * kPi / (6.0 * n * n); }
float isocubeTexelSolidAngleAt(glm::vec3, float n) { return 4.0f * conv::kPi / (6.0f * n * n); }

glm::vec2 isocubeFacesDirToUv(glm::vec3 d) { return mapping::cubeFacesDirToUv(isocubeWarpDir(d)); }

bool isocubeFacesUvToDir(glm::vec2 uv, glm::vec3& d) {
  glm::vec3 w;
  mapping::cubeFacesUvToDir(uv, w);
  d = isocubeUnwarpDir(w);
  return true;
}

}  // namespace shadelab::mapping
