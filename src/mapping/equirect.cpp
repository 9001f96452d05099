#include "mapping/equirect.h"

#include <cmath>

#include "core/conventions.h"

namespace shadelab::equirect {
using conv::kPi;

glm::vec2 equirectDirToUv(glm::vec3 d) {
  // theta = arccos(y) as atan2(|xz|, y): well conditioned at the poles, and the GPU's atan is
  // more accurate than its acos (llvmpipe's acos is ~1e-4 rad off, 0.013 texels of a 512 map).
  const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
  const float phi = std::atan2(d.x, -d.z);
  return {0.5f + phi / (2.0f * kPi), theta / kPi};
}

glm::vec3 equirectUvToDir(glm::vec2 uv) {
  const float phi = (uv.x - 0.5f) * 2.0f * kPi, theta = uv.y * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

glm::vec2 equirectUvDelta(glm::vec3 from, glm::vec3 to) {
  glm::vec2 d = equirectDirToUv(to) - equirectDirToUv(from);
  d.x -= std::floor(d.x + 0.5f);  // into [-0.5, 0.5): the short way round
  return d;
}

double equirectTexelSolidAngle(int j, int w, int h) {
  const double t0 = double(kPi) * j / h, t1 = double(kPi) * (j + 1) / h;
  return (2.0 * double(kPi) / w) * (std::cos(t0) - std::cos(t1));
}

}  // namespace shadelab::equirect
