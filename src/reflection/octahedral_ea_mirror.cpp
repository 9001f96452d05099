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
glm::vec3 octahedralEqualAreaMirror(const Texture2D& map, const Environment& env, const Surface& s, bool filtered, int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = env.envFromWorld * rf.r;
  const float lod = footprintLod(rf.footprint, 4.0f * 3.14159265f / (float(n) * float(n)), float(map.maxLevel()));
  return map.sampleLod(sphere2d::octahedralEqualAreaDirToUv(d), lod);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * octahedralEqualAreaMirror(*map, *env, s, filtered, n); };
}

}  // namespace shadelab::twin::octahedral_ea_mirror
