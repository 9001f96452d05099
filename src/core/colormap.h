// A diverging colour map for signed values (SH basis functions): blue < 0, white 0, red > 0,
// as linear radiance (shown unchanged with tonemap "clamp", exposure 0). GLSL twin:
// glsl/common/colormap.glsl. Stops: ColorBrewer RdBu (Brewer 2002), linear between them in sRGB.
#pragma once
#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace shadelab {

inline glm::vec3 srgbToLinearColor(glm::vec3 c) {
  return glm::mix(c / 12.92f, glm::pow((c + 0.055f) / 1.055f, glm::vec3(2.4f)), glm::step(glm::vec3(0.04045f), c));
}

// t in [-1, 1] (clamped): the sRGB colour (for a legend drawn in sRGB).
inline glm::vec3 divergingSrgb(float t) {
  static const glm::vec3 kStops[5] = {{0.020f, 0.188f, 0.380f}, {0.263f, 0.576f, 0.765f}, {0.969f, 0.969f, 0.969f},
                                      {0.839f, 0.376f, 0.302f}, {0.404f, 0.000f, 0.122f}};
  const float x = (std::clamp(t, -1.0f, 1.0f) + 1.0f) * 2.0f;
  const int i = std::min(int(std::floor(x)), 3);
  return glm::mix(kStops[i], kStops[i + 1], x - float(i));
}
inline glm::vec3 divergingColor(float t) { return srgbToLinearColor(divergingSrgb(t)); }

}  // namespace shadelab
