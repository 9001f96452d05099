// Texel density of a map on the sphere, as a heatmap: how much solid angle one texel covers
// where the normal points, against the map's mean (4 pi / texels). GLSL twin:
// glsl/inspect/texel_density.glsl.
#include <cmath>
#include <string>

#include "core/diff.h"
#include "technique/technique.h"
#include "core/conventions.h"
#include "technique/rows.h"

namespace shadelab::twin::texel_density {

extern const char* const kFormula = "colour = turbo((log2(dOmega_texel(n) / (4 pi / texels)) + 2) / 4), as linear radiance";

// Texel solid angle where d lands over the mean texel solid angle, by the map's name (formulas
// in src/mapping/: equirect (pi/2) sin theta; cube (6/pi)(1+x^2+y^2)^-3/2; paraboloid
// 8 / (pi (1+|p|^2)^2); octahedral 1 / (pi |o|^3); the equal-area maps 1).
float texelDensity(const std::string& map, glm::vec3 d) {
  d = glm::normalize(d);
  const float pi = conv::kPi;
  if (map == "equirect") return 0.5f * pi * std::sqrt(std::max(0.0f, 1.0f - d.y * d.y));
  if (map == "cube") {
    const glm::vec3 a = glm::abs(d);
    const float ma = std::max(a.x, std::max(a.y, a.z)), q = 1.0f / (ma * ma);
    return (6.0f / pi) / (q * std::sqrt(q));
  }
  if (map == "paraboloid") {  // front = our -Z
    const float z = std::abs(d.z), q = (1.0f - z) / (1.0f + z);
    return 8.0f / (pi * (1.0f + q) * (1.0f + q));
  }
  if (map == "octahedral") {
    const float l = glm::length(d / (std::abs(d.x) + std::abs(d.y) + std::abs(d.z)));
    return 1.0f / (pi * l * l * l);
  }
  return 1.0f;  // sinusoidal, sphere map, isocube, equal-area octahedral
}

// The heatmap's sRGB colour as linear radiance: shown unchanged with output.tonemap = "clamp"
// and output.exposure = 0.
glm::vec3 srgbToLinear(glm::vec3 c) {
  return glm::mix(c / 12.92f, glm::pow((c + 0.055f) / 1.055f, glm::vec3(2.4f)), glm::step(glm::vec3(0.04045f), c));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::string map = in.params.choice("map");
  return [=](const Surface& s) { return srgbToLinear(turbo((std::log2(texelDensity(map, s.normal)) + 2.0f) / 4.0f)); };
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "texel-density",
      .family = "inspect",
      .summary = "Where a map spends its texels: solid angle per texel on the sphere, as a heatmap",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::choice("map", {"equirect", "sinusoidal", "spheremap", "cube", "isocube", "paraboloid", "octahedral", "octahedral-ea"}, 3, "the map whose texel density is shown (blue: large texels, red: small)")},
      .glsl = "inspect/texel_density.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .environment = EnvironmentUse::never()};
}

}  // namespace shadelab::twin::texel_density
