// Equirectangular (latitude-longitude) map, Blinn & Newell 1976.
// Seed form: rho = arccos(-r_z), phi = atan2(r_y, r_x) in the seed's Z-up frame. With
// seed (x, y, z) = ours (-z, x, -y) (core/conventions.h) that is
//   theta = arccos(r_y)          polar angle from +Y: v = theta / pi  (v = 0 is the top row)
//   phi   = atan2(r_x, -r_z)     azimuth, 0 looking down -Z: u = 0.5 + phi / (2 pi)
// so the map's centre is the direction a default camera looks at, and u grows towards +X.
// Singularities: the two poles (v = 0, 1); seam at phi = +-pi (u = 0 = 1).
#pragma once
#include <glm/glm.hpp>

namespace shadelab::mapping {

glm::vec2 equirectDirToUv(glm::vec3 dir);  // dir need not be unit length; not zero
glm::vec3 equirectUvToDir(glm::vec2 uv);    // unit vector

// Texture-coordinate change for a small change dd of the unit direction d: the Jacobian of
// equirectDirToUv applied to dd (no wrap at the seam, hence no mip line there; no atan2).
// |du| is capped at 1/2, the most a finite difference across a pole can give.
glm::vec2 equirectUvDifferential(glm::vec3 d, glm::vec3 dd);

// Solid angle of texel (i, j) of a w x h map: (2 pi / w) (cos theta0 - cos theta1).
double equirectTexelSolidAngle(int j, int w, int h);

}  // namespace shadelab::mapping
