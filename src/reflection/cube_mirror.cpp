// Mirror reflection from a cube map. GLSL twin: glsl/reflection/cube_mirror.glsl.
#include "mapping/cubemap.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::cube_mirror {

// Greene 1986, "Environment Mapping and Other Applications of World Projections"; GL cube maps.
extern const char* const kFormula = "L = F0 * L_cube(r), r = 2(n.v)n - v; face = major axis of r, (s, t) = ((sc/|ma| + 1)/2, (tc/|ma| + 1)/2)";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "cube", p.integer("size"), "u_map");
}

// Greene 1986, "Environment Mapping and Other Applications of World Projections"; GL cube maps; LOD from the reflected footprint (mirror_common.h).
glm::vec3 cubeMirror(const CubeTexture& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, d, mapping::cubeTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, cubeMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "cube-mirror",
                       .summary = "Mirror reflection from a cube map (GL cube texture, seamless)",
                       .formula = kFormula,
                       .glsl = "reflection/cube_mirror.glsl",
                       .size = 256,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::cube_mirror
