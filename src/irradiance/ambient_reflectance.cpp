// Ambient reflectance R_A(v): the view-dependent ambient term. GLSL twin:
// glsl/irradiance/ambient_reflectance.glsl.
#include <algorithm>
#include <cmath>
#include <memory>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "irradiance/lobe_integral.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ambient_reflectance {

// RTR 4th ed. §10.6 (ambient reflectance); normalised Phong (Lafortune & Willems 1994) and
// Blinn-Phong ((s + 8) / 8pi, RTR §7.8.1).
extern const char* const kFormula =
    "L_o(v) = R_A(v) L_A, R_A(v) = int f(l, v) cos theta_i dw_i = rho_d + rho_s T(n.v, s); T tabulated";

// The table's size and range; the shader reads them from the texture's size and u_lobeMaxExponent.
constexpr int kViewCells = 32, kExponentCells = 32;  // table size: cos theta_v x log exponent
constexpr double kMaxExponent = 4096;

// Table row t in [0, 1] <-> exponent s = (1 + kMaxExponent)^t - 1 (log spacing).
double exponentOf(double t) { return std::pow(1.0 + kMaxExponent, t) - 1.0; }
float exponentCoord(float s) { return float(std::log2(1.0 + s) / std::log2(1.0 + kMaxExponent)); }

// The table: red = Phong, green = Blinn-Phong; columns cos theta_v in [0, 1], rows log exponent;
// each texel T(cos theta_v, s) by the reference's integral (irradiance/lobe_integral.h).
Image lobeTable() {
  Image img(kViewCells, kExponentCells);
  const irradiance::LobeQuadrature rule(8);
#pragma omp parallel for
  for (int j = 0; j < kExponentCells; ++j)
    for (int i = 0; i < kViewCells; ++i) {
      const double cosV = double(i) / (kViewCells - 1), s = exponentOf(double(j) / (kExponentCells - 1));
      img.at(i, j) = glm::vec3(float(irradiance::phongLobeIntegral(cosV, s, rule)), float(irradiance::blinnPhongLobeIntegral(cosV, s, rule)), 0.0f);
    }
  return img;
}

Precomputed precompute(const Environment& env, const ParamValues&) {
  Precomputed p;
  p.textures["u_lobeTable"] = Texture2D::fromImage(lobeTable(), Wrap::ClampToEdge, Wrap::ClampToEdge, false);
  p.floats["u_lobeMaxExponent"] = float(kMaxExponent);
  p.vec3s["u_envMeanRadiance"] = irradiance::meanRadiance(env).all;
  return p;
}

// Texel centres hold the exact grid values: cos theta_v = i / (N - 1).
glm::vec2 tableUv(float cosV, float exponent) {
  return {(cosV * (kViewCells - 1) + 0.5f) / kViewCells, (exponentCoord(exponent) * (kExponentCells - 1) + 0.5f) / kExponentCells};
}

// RTR 4th ed. §10.6: R_A = rho_d + rho_s T for Phong (1) and Blinn-Phong (2), rho_d for Lambert (0).
glm::vec3 ambientReflectance(const Texture2D& table, int brdf, glm::vec3 diffuse, glm::vec3 specular, float exponent,
                             glm::vec3 n, glm::vec3 v) {
  if (brdf == 0) return diffuse;
  const glm::vec3 t = table.sampleLod(tableUv(std::clamp(glm::dot(n, v), 0.0f, 1.0f), exponent), 0.0f);
  return diffuse + specular * (brdf == 1 ? t.r : t.g);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* table = &in.pre.texture("u_lobeTable");
  const int brdf = in.params.integer("brdf");
  const glm::vec3 kd = in.params.vec("diffuse"), ks = in.params.vec("specular");
  const float s = in.params.real("exponent");
  const glm::vec3 la = in.params.flag("ambient_from_env") ? in.pre.vec3("u_envMeanRadiance") : in.params.vec("ambient_radiance");
  return [=](const Surface& x) { return ambientReflectance(*table, brdf, kd, ks, s, x.normal, x.view) * la; };
}

// The integral at each pixel's own view angle and exponent (no table): closed form in the
// azimuth, Gauss-Legendre over the lobe angle (irradiance/lobe_integral.h), 8 x quality nodes a cut.
CpuShader reference(const ShadeInputs& in) {
  const int brdf = in.params.integer("brdf");
  const glm::vec3 kd = in.params.vec("diffuse"), ks = in.params.vec("specular");
  const double s = in.params.real("exponent");
  const glm::vec3 la = in.params.flag("ambient_from_env") ? irradiance::meanRadiance(in.env).all : in.params.vec("ambient_radiance");
  auto rule = std::make_shared<const irradiance::LobeQuadrature>(8 * std::max(in.referenceQuality, 1));
  return [=](const Surface& x) {
    if (brdf == 0) return kd * la;
    const double nv = std::clamp(double(glm::dot(x.normal, x.view)), 0.0, 1.0);
    const double t = brdf == 2 ? irradiance::blinnPhongLobeIntegral(nv, s, *rule) : irradiance::phongLobeIntegral(nv, s, *rule);
    return (kd + ks * float(t)) * la;
  };
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ambient-reflectance",
      .family = "irradiance",
      .question = kAmbientReflectanceQuestion,
      .summary = "View-dependent ambient: R_A(v) L_A for Lambert, Phong, Blinn-Phong (table)",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = {P::integer("brdf", 2, 0, 2, "", "0 Lambert, 1 normalised Phong, 2 normalised Blinn-Phong"),
                 P::color("diffuse", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_d"),
                 P::color("specular", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_s, the specular lobe's albedo at normal incidence"),
                 P::real("exponent", 32.0f, 0, 4096, "", "Phong / Blinn-Phong exponent s").sweepingMaterial({8.0f, 128.0f, 512.0f}),
                 P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)"),
                 P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A when ambient_from_env is false")},
      .precompute = precompute,
      .glsl = "irradiance/ambient_reflectance.glsl",
      .cpu = cpuTwin,
      .tolerance = kTableTolerance,
      .reference = reference,
      .environment = EnvironmentUse::whenFlag("ambient_from_env")};
}

}  // namespace shadelab::twin::ambient_reflectance
