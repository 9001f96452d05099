// Mirror reflection from a sinusoidal equal-area map. GLSL twin: glsl/reflection/sinusoidal_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::sinusoidal_mirror {

// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection).
extern const char* const kFormula = "L = F0 * L(x, y), x = (lambda - lambda0) cos(phi), y = phi";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "sinusoidal", p.integer("size"), "u_map");
}

// Snyder 1987, "Map Projections: A Working Manual" (sinusoidal projection); LOD from the reflected footprint (mirror_common.h).
glm::vec3 sinusoidalMirror(const Texture2D& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::sinusoidalDirToUv(d), mapping::sinusoidalTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, sinusoidalMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "sinusoidal-mirror",
                       .summary = "Mirror reflection from a sinusoidal equal-area map",
                       .formula = kFormula,
                       .glsl = "reflection/sinusoidal_mirror.glsl",
                       .size = 512,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::sinusoidal_mirror
