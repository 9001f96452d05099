// Mirror reflection from an equal-area octahedral map. GLSL twin: glsl/reflection/octahedral_ea_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::octahedral_ea_mirror {

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD".
extern const char* const kFormula = "L = F0 * L(u, v), r = sqrt(1 - |r_y|), |v| = 2 r phi / pi, |u| = r - |v|, phi = atan(|r_z|, |r_x|)";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  return precomputeMap(env, "octahedral-ea", p.integer("size"), "u_map");
}

// Clarberg 2008, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD"; LOD from the reflected footprint (mirror_common.h).
glm::vec3 octahedralEqualAreaMirror(const Texture2D& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::octahedralEqualAreaDirToUv(d), mapping::octahedralEqualAreaTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, octahedralEqualAreaMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "octahedral-ea-mirror",
                       .summary = "Mirror reflection from an equal-area octahedral map",
                       .formula = kFormula,
                       .glsl = "reflection/octahedral_ea_mirror.glsl",
                       .size = 512,
                       .precompute = precompute,
                       .cpu = cpuTwin});
}

}  // namespace shadelab::twin::octahedral_ea_mirror
