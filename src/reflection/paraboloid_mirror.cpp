// Mirror reflection from a dual paraboloid map. GLSL twin: glsl/reflection/paraboloid_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::paraboloid_mirror {

// Heidrich & Seidel 1998, "View-independent Environment Maps".
extern const char* const kFormula = "L = F0 * L(u, v), (u, v) = (r_x, r_y) / (2(1 + r_z)) + 1/2 on the front half, -r_z on the back";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "paraboloid", p.integer("size"), "u_map");
}

// Heidrich & Seidel 1998, "View-independent Environment Maps"; LOD from the reflected footprint (mirror_common.h).
glm::vec3 paraboloidMirror(const Texture2D& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::paraboloidDirToUv(d), mapping::paraboloidTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, paraboloidMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "paraboloid-mirror",
                       .summary = "Mirror reflection from a dual paraboloid map",
                       .formula = kFormula,
                       .glsl = "reflection/paraboloid_mirror.glsl",
                       .size = 256,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::paraboloid_mirror
