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
glm::vec3 sinusoidalMirror(const Texture2D& map, const Environment& env, const Surface& s, bool filtered, int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = env.envFromWorld * rf.r;
  const float lod = footprintLod(rf.footprint, 3.14159265f * 3.14159265f / (float(n) * float(n)), float(map.maxLevel()));
  return map.sampleLod(sphere2d::sinusoidalDirToUv(d), lod);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  const Environment* env = &in.env;
  return [=](const Surface& s) { return f0 * sinusoidalMirror(*map, *env, s, filtered, n); };
}

}  // namespace shadelab::twin::sinusoidal_mirror
