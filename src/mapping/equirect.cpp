#include "mapping/equirect.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"

namespace shadelab::mapping {
using conv::kPi;

glm::vec3 equirectUvToDir(glm::vec2 uv) {
  const float phi = (uv.x - 0.5f) * 2.0f * kPi, theta = uv.y * kPi;
  const float s = std::sin(theta);
  return {s * std::sin(phi), std::cos(theta), -s * std::cos(phi)};
}

glm::vec2 equirectUvDifferential(glm::vec3 d, glm::vec3 dd) {
  // u = 1/2 + atan2(x, -z) / 2pi, v = atan2(rho, y) / pi with rho = |(x, z)|, |d| = 1.
  const float rho2 = std::max(d.x * d.x + d.z * d.z, 1e-12f), rho = std::sqrt(rho2);
  const float du = (-d.z * dd.x + d.x * dd.z) / (2.0f * kPi * rho2);
  const float dv = (d.y * (d.x * dd.x + d.z * dd.z) / rho - rho * dd.y) / kPi;
  return {glm::clamp(du, -0.5f, 0.5f), dv};
}

double equirectTexelSolidAngle(int j, int w, int h) {
  const double pi = conv::kPiD, t0 = pi * j / h, t1 = pi * (j + 1) / h;
  return (2.0 * pi / w) * (std::cos(t0) - std::cos(t1));
}

}  // namespace shadelab::mapping
