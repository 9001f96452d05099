// Mirror reflection from an octahedral map. GLSL twin: glsl/reflection/octahedral_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::octahedral_mirror {

// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps".
extern const char* const kFormula = "L = F0 * L(p), p = r.xz / (|r_x| + |r_y| + |r_z|) (+Y at the centre), the lower half folded out";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "octahedral", p.integer("size"), "u_map");
}

// Engelhardt & Dachsbacher 2008, "Octahedron Environment Maps"; LOD from the reflected footprint (mirror_common.h).
glm::vec3 octahedralMirror(const Texture2D& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::octahedralDirToUv(d), mapping::octahedralTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, octahedralMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "octahedral-mirror",
                       .summary = "Mirror reflection from an octahedral map",
                       .formula = kFormula,
                       .glsl = "reflection/octahedral_mirror.glsl",
                       .size = 512,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::octahedral_mirror
