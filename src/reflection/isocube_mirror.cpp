// Mirror reflection from an isocube (equal-area cube). GLSL twin: glsl/reflection/isocube_mirror.glsl.
#include "mapping/isocube.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::isocube_mirror {

// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h).
extern const char* const kFormula = "L = F0 * L_cube(warp(r)): the equal-area warp of the face coordinates, then the cube hardware";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "isocube", p.integer("size"), "u_map");
}

// Wan, Wong & Leung 2007, "Isocube: Exploiting the Cubemap Hardware" (warp: see mapping/isocube.h); LOD from the reflected footprint (mirror_common.h).
glm::vec3 isocubeMirror(const CubeTexture& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::isocubeWarpDir(d), mapping::isocubeTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, isocubeMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "isocube-mirror",
                       .summary = "Mirror reflection from an equal-area isocube, through the cube hardware",
                       .formula = kFormula,
                       .glsl = "reflection/isocube_mirror.glsl",
                       .size = 256,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::isocube_mirror
