#include "technique/technique.h"

namespace shadelab {

const char* quantityName(Quantity q) { return q == Quantity::Radiance ? "radiance" : "irradiance"; }
float quantityToRadiance(Quantity q) { return q == Quantity::Radiance ? 1.0f : 1.0f / 3.14159265358979323846f; }

size_t Precomputed::bytes() const {
  size_t n = vec3s.size() * sizeof(glm::vec3) + floats.size() * sizeof(float);
  for (const auto& [name, tex] : textures) n += tex.bytes();
  for (const auto& [name, tex] : cubes) n += tex.bytes();
  for (const auto& [name, a] : vec3Arrays) n += a.size() * sizeof(glm::vec3);
  return n;
}

const ParamSpec* Technique::param(const std::string& n) const {
  for (const ParamSpec& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

}  // namespace shadelab
