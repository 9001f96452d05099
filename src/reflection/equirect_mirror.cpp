// Mirror reflection from an equirectangular map. GLSL twin: glsl/reflection/equirect_mirror.glsl.
#include <glm/glm.hpp>

#include "technique/technique.h"

namespace shadelab::twin::equirect_mirror {

// Blinn & Newell 1976; RTR 4th ed. §10.4.1. Mapped to our axes in mapping/equirect.h.
extern const char* const kFormula =
    "L = F0 * L_env(r), r = 2(n.v)n - v; seed lat-long: rho = arccos(-r_z), phi = atan2(r_y, r_x)";

// r and its change to the next pixel; the neighbour's reflection uses its own normal and view.
glm::vec3 equirectMirror(const Environment& env, const Surface& s, bool filtered) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  if (!filtered) return env.environmentRadiance(r, glm::vec3(0.0f), glm::vec3(0.0f));
  const glm::vec3 rx = glm::reflect(-(s.view + s.dVdx), glm::normalize(s.normal + s.dNdx));
  const glm::vec3 ry = glm::reflect(-(s.view + s.dVdy), glm::normalize(s.normal + s.dNdy));
  return env.environmentRadiance(r, rx - r, ry - r);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * equirectMirror(*env, s, filtered); };
}

}  // namespace shadelab::twin::equirect_mirror
