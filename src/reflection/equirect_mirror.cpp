// Mirror reflection from an equirectangular map. GLSL twin: glsl/reflection/equirect_mirror.glsl.
#include "reflection/mirror_common.h"
#include "technique/rows.h"

namespace shadelab::twin::equirect_mirror {

// Blinn & Newell 1976; RTR 4th ed. §10.4.1. Mapped to our axes in mapping/equirect.h.
extern const char* const kFormula =
    "L = F0 * L_env(r), r = 2(n.v)n - v; seed lat-long: rho = arccos(-r_z), phi = atan2(r_y, r_x)";

// The environment towards r, its LOD from the footprint's edges dx, dy (GL's isotropic rule).
glm::vec3 equirectMirror(const Environment& env, glm::vec3 r, glm::vec3 dx, glm::vec3 dy) {
  return env.environmentRadiance(r, dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const MirrorFiltering filter = mirrorFiltering(in.params);
  const Environment* env = &in.env;
  return [=](const Surface& s) {
    return f0 * filteredMirror(s, filter, [&](glm::vec3 r, glm::vec3 dx, glm::vec3 dy) { return equirectMirror(*env, r, dx, dy); });
  };
}

// The pixel's true mean: its footprint supersampled in the source at level 0 (mirror_common.h).
CpuShader reference(const ShadeInputs& in) { return mirrorReference(in); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "equirect-mirror",
      .family = "reflection",
      .question = kMirrorQuestion,
      .summary = "Mirror reflection looked up in the equirectangular environment",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = mirrorFilterParams(),
      .glsl = "reflection/equirect_mirror.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference,
      .branchTolerances = {kAnisotropicMirrorTolerance},
      .environment = EnvironmentUse::shaded()};
}

}  // namespace shadelab::twin::equirect_mirror
