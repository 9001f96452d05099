// Equirectangular (latitude-longitude) map, Blinn & Newell 1976.
// Seed form: rho = arccos(-r_z), phi = atan2(r_y, r_x) in the seed's Z-up frame. With
// seed (x, y, z) = ours (-z, x, -y) (core/conventions.h) that is
//   theta = arccos(r_y)          polar angle from +Y: v = theta / pi  (v = 0 is the top row)
//   phi   = atan2(r_x, -r_z)     azimuth, 0 looking down -Z: u = 0.5 + phi / (2 pi)
// so the map's centre is the direction a default camera looks at, and u grows towards +X.
// Singularities: the two poles (v = 0, 1); seam at phi = +-pi (u = 0 = 1).
#pragma once
#include <glm/glm.hpp>

#include <cmath>

#include "core/conventions.h"

namespace shadelab::mapping {

// dir need not be unit length; not zero. Inline: resample (maps.cpp) takes one a sample.
inline glm::vec2 equirectDirToUv(glm::vec3 d) {
  // theta = arccos(y) as atan2(|xz|, y): well conditioned at the poles, and the GPU's atan is
  // more accurate than its acos (llvmpipe's acos is ~1e-4 rad off, 0.013 texels of a 512 map).
  const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
  const float phi = std::atan2(d.x, -d.z);
  return {0.5f + phi / (2.0f * conv::kPi), theta / conv::kPi};
}
glm::vec3 equirectUvToDir(glm::vec2 uv);    // unit vector

// Texture-coordinate change for a small change dd of the unit direction d: the Jacobian of
// equirectDirToUv applied to dd (no wrap at the seam, hence no mip line there; no atan2).
// |du| is capped at 1/2, the most a finite difference across a pole can give.
glm::vec2 equirectUvDifferential(glm::vec3 d, glm::vec3 dd);

// Solid angle of texel (i, j) of a w x h map: (2 pi / w) (cos theta0 - cos theta1).
double equirectTexelSolidAngle(int j, int w, int h);

}  // namespace shadelab::mapping
