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
glm::vec3 octahedralMirror(const Texture2D& map, const Environment& env, const Surface& s, bool filtered, int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = env.envFromWorld * rf.r;
  const float lod = footprintLod(rf.footprint, sphere2d::octahedralTexelSolidAngleAt(d, float(n)), float(map.maxLevel()));
  return map.sampleLod(sphere2d::octahedralDirToUv(d), lod);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * octahedralMirror(*map, *env, s, filtered, n); };
}

}  // namespace shadelab::twin::octahedral_mirror
