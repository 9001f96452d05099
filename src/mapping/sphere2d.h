// Maps of the sphere onto one square or rectangular image (2D textures): each gives
// direction -> uv in [0, 1]^2, uv -> direction (false outside its valid area) and, where it has
// one, the analytic solid angle of a texel. GLSL twins: glsl/mapping/<name>.glsl.
#pragma once
#include <glm/glm.hpp>

namespace shadelab::mapping {

// Dual paraboloid (Heidrich & Seidel 1998): two hemispheres side by side in a 2:1 image, front
// (+z of the map frame = our -Z, the default view) left, back right. Per half, with
// p = (r_x, r_y) / (1 + r_z) in the unit disc: (u, v) = p / 2 + 1/2, image y down.
// Solid angle density 4 / (1 + |p|^2)^2 per unit of p: no singularity, 1:4 density ratio.
glm::vec2 paraboloidDirToUv(glm::vec3 d);
bool paraboloidUvToDir(glm::vec2 uv, glm::vec3& d);
// Exact inner integral of 4 / (1 + x^2 + y^2)^2 over the disc-clipped chord, Gauss over x.
double paraboloidTexelSolidAngle(int i, int j, int w, int h);

// Octahedral (Engelhardt & Dachsbacher 2008): |x| + |y| + |z| = 1 unfolded into a square; the
// square's centre is +Y (up), its corners -Y.
glm::vec2 octahedralDirToUv(glm::vec3 d);
bool octahedralUvToDir(glm::vec2 uv, glm::vec3& d);
// Exact: each texel piece between creases is a planar polygon on the octahedron, so it projects
// to a spherical polygon (Van Oosterom & Strackee 1983 triangle formula).
double octahedralTexelSolidAngle(int i, int j, int w, int h);

// Equal-area octahedral (Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using
// SIMD"): the same layout, every texel 4 pi / n^2.
glm::vec2 octahedralEqualAreaDirToUv(glm::vec3 d);
bool octahedralEqualAreaUvToDir(glm::vec2 uv, glm::vec3& d);

// Sinusoidal equal-area projection (the seed's "Mercator equal area"): x = (lambda - lambda0)
// cos phi, y = phi, in a 2:1 image, lambda0 = 0 at -Z, phi = latitude (+Y up), image y down.
// Texels outside |x| <= pi cos phi are unused: the resampler fills them with the nearest valid
// radiance so that filtering near the edge never reads garbage.
glm::vec2 sinusoidalDirToUv(glm::vec3 d);
bool sinusoidalUvToDir(glm::vec2 uv, glm::vec3& d);
double sinusoidalTexelSolidAngle(int i, int j, int w, int h);  // clipped area, exact

// Sphere map (OpenGL GL_SPHERE_MAP; a mirror ball seen from +z of its frame, i.e. photographed
// by a camera looking down -z): m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2), (s, t) = (r_x / m + 1/2,
// -r_y / m + 1/2) (image y down). r = (0, 0, -1) is the whole rim. dOmega = 4 dA on the unit
// disc, so a texel subtends 4 x its area inside the disc.
glm::vec2 sphereMapDirToUv(glm::vec3 rEye);
bool sphereMapUvToDir(glm::vec2 uv, glm::vec3& rEye);
double sphereMapTexelSolidAngle(int i, int j, int w, int h);

// Debevec angular map (light probe, input): (u, v) in [-1, 1]^2, |(u, v)| = theta / pi with
// theta the angle from the centre direction. The centre is +z of the map frame, back towards
// the camera that photographed the ball, as in the sphere map (Debevec's r = acos(D_z) / (pi
// |D_xy|) puts +z at the centre; formulas.md notes the text and formula disagree).
// Local texel solid angle where a direction lands (footprint LOD), twins in sphere2d.glsl.
float paraboloidTexelSolidAngleAt(glm::vec3 d, float n);
float octahedralTexelSolidAngleAt(glm::vec3 d, float n);
// The equal-area maps: the same everywhere (n: the layout's height).
float octahedralEqualAreaTexelSolidAngleAt(glm::vec3 d, float n);  // 4 pi / n^2
float sinusoidalTexelSolidAngleAt(glm::vec3 d, float n);           // pi^2 / n^2 (2n x n, lambda x phi)
float sphereMapTexelSolidAngleAt(glm::vec3 d, float n);            // 16 / n^2 (dOmega = 4 dA on the disc)

glm::vec2 angularDirToUv(glm::vec3 d);
bool angularUvToDir(glm::vec2 uv, glm::vec3& d);
// Density pi sin(pi rho) / rho on the unit disc; iterated Gauss over the disc-clipped texel.
double angularTexelSolidAngle(int i, int j, int w, int h);

}  // namespace shadelab::mapping
