// Mirror reflection from a sphere map made for one view. GLSL twin: glsl/reflection/spheremap_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"

namespace shadelab::twin::spheremap_mirror {

// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP.
extern const char* const kFormula = "L = F0 * L(s, t), m = 2 sqrt(r_x^2 + r_y^2 + (r_z + 1)^2), (s, t) = (r_x/m + 1/2, r_y/m + 1/2), r in the map's view frame";

// The environment resampled into the map (solid-angle weighted), mipmapped.
Precomputed precompute(const Environment& env, const ParamValues& p) {
  const glm::mat3 frame = viewFrame(p.vec("view"));
  Precomputed pre = precomputeMap(env, "spheremap", p.integer("size"), "u_map", frame);
  pre.vec3s["u_mapFrameX"] = frame[0];
  pre.vec3s["u_mapFrameY"] = frame[1];
  pre.vec3s["u_mapFrameZ"] = frame[2];
  return pre;
}

// Miller & Hoffman 1984; OpenGL GL_SPHERE_MAP; LOD from the reflected footprint (mirror_common.h).
glm::vec3 sphereMapMirror(const Texture2D& map, const Environment& env, const glm::mat3& frame, const Surface& s, bool filtered, int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = glm::transpose(frame) * (env.envFromWorld * rf.r);
  const float lod = footprintLod(rf.footprint, 16.0f / (float(n) * float(n)), float(map.maxLevel()));
  return map.sampleLod(sphere2d::sphereMapDirToUv(d), lod);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  const Environment* env = &in.env;
  const glm::vec3 fx = in.pre.vec3s.at("u_mapFrameX"), fy = in.pre.vec3s.at("u_mapFrameY"), fz = in.pre.vec3s.at("u_mapFrameZ");
  const glm::mat3 frame(fx, fy, fz);
  return [=](const Surface& s) { return f0 * sphereMapMirror(*map, *env, frame, s, filtered, n); };
}

}  // namespace shadelab::twin::spheremap_mirror
