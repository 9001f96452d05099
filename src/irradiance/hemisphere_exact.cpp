// Hemisphere lighting (exact form). GLSL twin: glsl/irradiance/hemisphere_exact.glsl.
#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "technique/technique.h"

namespace shadelab::twin::hemisphere_exact {

// RTR 4th ed. §10.6: a uniform sky over a uniform ground, cos theta = n.up.
extern const char* const kFormula = "E = pi (L_sky (1 + cos theta) / 2 + L_ground (1 - cos theta) / 2)";

// Sky and ground radiance from the environment: mean radiance of its upper and lower halves.
Precomputed precompute(const Environment& env, const ParamValues&) {
  const irradiance::MeanRadiance m = irradiance::meanRadiance(env);
  Precomputed p;
  p.vec3s["u_envSkyRadiance"] = m.upper;
  p.vec3s["u_envGroundRadiance"] = m.lower;
  return p;
}

// RTR 4th ed. §10.6: a uniform sky over a uniform ground, cos theta = n.up.
glm::vec3 hemisphereExact(glm::vec3 n, glm::vec3 sky, glm::vec3 ground) {
  const float c = n.y;
  return conv::kPi * (sky * (1.0f + c) * 0.5f + ground * (1.0f - c) * 0.5f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const bool env = in.params.flag("from_env");
  const glm::vec3 sky = env ? in.pre.vec3s.at("u_envSkyRadiance") : in.params.vec("sky_radiance");
  const glm::vec3 ground = env ? in.pre.vec3s.at("u_envGroundRadiance") : in.params.vec("ground_radiance");
  return [=](const Surface& s) { return hemisphereExact(s.normal, sky, ground); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

}  // namespace shadelab::twin::hemisphere_exact
