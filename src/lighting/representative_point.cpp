// Karis's representative point (Karis 2013, "Real Shading in Unreal Engine 4", §"Area lights"):
// GGX specular from a sphere light evaluated as a point light at the point of the sphere nearest the
// reflected ray, its lobe widened to alpha' = min(alpha + c R/d, 1) and the energy renormalised by
// (alpha/alpha')^2; diffuse from Snyder's exact sphere irradiance. Or the point-light approximation:
// both at the centre. GLSL twin: glsl/lighting/representative_point.glsl (same names).
#include <algorithm>
#include <cmath>

#include "brdf/ggx.h"
#include "brdf/ltc.h"
#include "core/conventions.h"
#include "lighting/ggx_lights_reference.h"
#include "scene/lights/sphere.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::representative_point {

extern const char* const kFormula =
    "L_o = c_amb L_A + sum_k [rho/pi E_k + f_s(v, l_k) E_perp (n.l_k) (alpha/alpha')^2], l_k towards the sphere's point nearest "
    "r = 2 (n.v) n - v, E_perp = pi L min(R^2/d^2, 1), alpha' = min(alpha + c R/|p_k|, 1), c = 1/3 (UE4) or 1/2 (Bevy)";

namespace {

// The least alpha, the LTC fit's (a finite lobe at roughness 0).
constexpr float kMinAlpha = float(ltc::kMinAlpha);

struct Material {
  glm::vec3 albedo, f0, ambient;
  float alpha;
  int method;  // 0 Karis, 1 point
  float widening;
  bool renormalise;
};

Material materialOf(const ParamValues& p) {
  static const float kWidening[] = {1.0f / 3.0f, 0.5f};
  return {p.vec("albedo"), p.vec("f0"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"),
          std::max(p.real("roughness") * p.real("roughness"), kMinAlpha), p.integer("method"), kWidening[p.integer("widening")],
          p.flag("renormalise")};
}

// The direction towards the sphere's point nearest the reflected ray r (unnormalised: its length is
// the distance), Karis 2013 eq. 11: the centre moved towards the ray by at most the radius.
glm::vec3 representativePoint(glm::vec3 toCentre, glm::vec3 r, float radius) {
  const glm::vec3 centreToRay = glm::dot(toCentre, r) * r - toCentre;
  const float len = glm::length(centreToRay);
  return toCentre + centreToRay * (len > 0.0f ? std::min(radius / len, 1.0f) : 0.0f);
}

glm::vec3 representativePointLight(const Light& L, const Surface& s, const Material& m) {
  const glm::vec3 n = s.normal, v = s.view;
  const glm::vec3 toCentre = L.position - s.position;
  const float d2 = glm::dot(toCentre, toCentre);
  if (!(d2 > 0.0f)) return glm::vec3(0.0f);
  const float sin2 = std::min(L.radius * L.radius / d2, 1.0f);
  const glm::vec3 ePerp = conv::kPi * L.emission * sin2;
  const glm::vec3 lc = toCentre / std::sqrt(d2);
  if (m.method == 1) {  // a point light at the centre
    const float nl = std::max(glm::dot(n, lc), 0.0f);
    return (m.albedo / conv::kPi + ggx::ggxSpecular(n, v, lc, m.f0, m.alpha)) * ePerp * nl;
  }
  const glm::vec3 diffuse = m.albedo / conv::kPi * L.emission * float(sphereIrradianceExact(double(L.radius) * L.radius / d2, glm::dot(n, lc)));
  const glm::vec3 r = 2.0f * glm::dot(n, v) * n - v;
  const glm::vec3 q = representativePoint(toCentre, r, L.radius);
  const float dq = glm::length(q);
  if (!(dq > 0.0f)) return diffuse;
  const glm::vec3 l = q / dq;
  float norm = 1.0f;
  if (m.renormalise) {
    const float wide = std::min(m.alpha + m.widening * L.radius / dq, 1.0f);
    norm = (m.alpha / wide) * (m.alpha / wide);
  }
  return diffuse + ggx::ggxSpecular(n, v, l, m.f0, m.alpha) * ePerp * std::max(glm::dot(n, l), 0.0f) * norm;
}

}  // namespace

CpuShader cpuTwin(const ShadeInputs& in) {
  const Material m = materialOf(in.params);
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum = m.ambient;
    for (const Light& L : lights) sum += representativePointLight(L, s, m);
    return sum;
  };
}

CpuShader reference(const ShadeInputs& in) {
  const Material m = materialOf(in.params);
  return lambertGgxReference(in, m.albedo, m.f0, std::sqrt(m.alpha), m.ambient);  // the same alpha
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "representative-point",
      .family = "lighting",
      .question = kAreaSpecularQuestion,
      .summary = "GGX from sphere lights: Karis's representative point (widened, renormalised) or the point light; diffuse exact",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho (Lambert)"),
                 P::color("f0", {0.04f, 0.04f, 0.04f}, 0, 1, "", "F0, the specular reflectance at normal incidence (Schlick)"),
                 P::real("roughness", 0.3f, 0, 1, "", "r, GGX's perceptual roughness (alpha = r^2)").sweepingMaterial({0.05f, 0.15f, 0.5f, 1.0f}),
                 P::choice("method", {"karis", "point"}, 0, "the sphere's point nearest the reflected ray (Karis 2013), or its centre as a point light"),
                 P::choice("widening", {"1/3", "1/2"}, 0, "c in alpha' = alpha + c R/d: 1/3 in Unreal's notes, 1/2 in Bevy"),
                 P::flag("renormalise", true, "scale the specular by (alpha/alpha')^2 (Karis's energy normalisation)"),
                 P::color("ambient_reflectance", {0.5f, 0.5f, 0.5f}, 0, 1, "", "c_amb, the material's ambient colour"),
                 P::color("ambient_radiance", {0.03f, 0.03f, 0.03f}, 0, 1e6, "W/(m^2 sr)", "L_A, the constant ambient radiance")},
      .glsl = "lighting/representative_point.glsl",
      .cpu = cpuTwin,
      .tolerance = kTerminatorTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Sphere})};
}

}  // namespace shadelab::twin::representative_point
