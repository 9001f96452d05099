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
glm::vec3 paraboloidMirror(const Texture2D& map, const Environment& env, const Surface& s, bool filtered, int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = env.envFromWorld * rf.r;
  const float lod = footprintLod(rf.footprint, sphere2d::paraboloidTexelSolidAngleAt(d, float(n)), float(map.maxLevel()));
  return map.sampleLod(sphere2d::paraboloidDirToUv(d), lod);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * paraboloidMirror(*map, *env, s, filtered, n); };
}

}  // namespace shadelab::twin::paraboloid_mirror
