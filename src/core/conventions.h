// The lab's conventions, in one place (tested in tests/test_conventions.cpp).
//
// - World space is right-handed, +Y is up; cross(+X, +Y) = +Z.
// - A camera with no rotation looks down -Z; screen x goes right, image row 0 is the top.
// - Radiance is linear float RGB, in the primaries the input file stores (no colour management).
// - Directions passed to shading point *away* from the surface: the normal n, the view vector v
//   (towards the eye), the light vector l (towards the light).
// - Textures: texel row 0 of an image is row 0 of the texture (t = 0); image loaders keep the
//   file's top row first, and GL read-back is flipped so that both paths index images alike.
// - Seed formulas (Real-Time Rendering's Z-up frame, after Blinn & Newell 1976) are mapped with
//   seed (x, y, z) = ours (-z, x, -y), a proper rotation (det = +1): the seed's -z pole is our +y.
#pragma once
#include <glm/glm.hpp>
#include <numbers>

namespace shadelab::conv {

inline constexpr glm::vec3 kRight{1.0f, 0.0f, 0.0f};
inline constexpr glm::vec3 kUp{0.0f, 1.0f, 0.0f};
inline constexpr glm::vec3 kBack{0.0f, 0.0f, 1.0f};          // the camera looks down -kBack
inline constexpr glm::vec3 kCameraForward{0.0f, 0.0f, -1.0f};

// Seed (RTR, Z-up) axes expressed in ours, and back.
inline glm::vec3 fromSeedAxes(glm::vec3 s) { return {s.y, -s.z, -s.x}; }
inline glm::vec3 toSeedAxes(glm::vec3 o) { return {-o.z, o.x, -o.y}; }

// The one pi of the C++ side (GLSL: PI in glsl/common/constants.glsl, checked against this one).
inline constexpr float kPi = std::numbers::pi_v<float>;
inline constexpr double kPiD = std::numbers::pi;

}  // namespace shadelab::conv
