// Mirror reflection from a sphere map made for one view. GLSL twin: glsl/reflection/spheremap_mirror.glsl.
#include "mapping/sphere2d.h"
#include "reflection/mirror_common.h"
#include "technique/rows.h"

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
glm::vec3 sphereMapMirror(const Texture2D& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n) {
  const glm::vec3 d = toMap * r;
  return mapMirror(map, mapping::sphereMapDirToUv(d), mapping::sphereMapTexelSolidAngleAt(d, float(n)), dx, dy);
}

CpuShader cpuTwin(const ShadeInputs& in) { return mapMirrorTwin(in, sphereMapMirror); }

// Its registry row (technique/registry.cpp lists it): what every map mirror shares (mirror_common.h).
Technique row() {
  return mapMirrorRow({.name = "spheremap-mirror",
                       .summary = "Mirror reflection from a sphere map made for one view (view dependent)",
                       .formula = kFormula,
                       .glsl = "reflection/spheremap_mirror.glsl",
                       .size = 512,
                       .precompute = precompute,
                       .cpu = cpuTwin,
                       .extra = {P::direction("view", {0, 0, -1}, "the view the sphere map is made for (its camera's direction)")}});
}

}  // namespace shadelab::twin::spheremap_mirror
