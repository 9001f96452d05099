// The lobe LTC fits, drawn over the hemisphere of directions: each pixel's normal, as a world
// direction, is a direction w of the lobe's frame (n = +Z, towards the lessons' camera; the view v
// leans towards +X, so the hemisphere is seen from above the surface with the viewer on the right).
// Shown: GGX's f_s cos (F = 1), the fitted lobe A D(w) from the lab's table (brdf/ltc_table.h), the
// clamped cosine D_o before the transform, or their difference. GLSL twin: glsl/inspect/ltc_lobe.glsl.
#include <algorithm>
#include <cmath>

#include "brdf/ggx_microfacet.h"
#include "brdf/ltc_table.h"
#include "core/colormap.h"
#include "core/conventions.h"
#include "technique/rows.h"
#include "technique/technique.h"

namespace shadelab::twin::ltc_lobe {

// Heitz et al. 2016, eq. 1 (brdf/ltc_table.h): D(w) = D_o(M^-1 w / |M^-1 w|) |M^-1| / |M^-1 w|^3.
extern const char* const kFormula =
    "colour = red(f / peak): f = f_GGX(v, w) (n.w) | A D_o(M^-1 w / |M^-1 w|) |M^-1| / |M^-1 w|^3 | D_o(w) = max(w.z, 0) / pi; "
    "difference: diverging((LTC - GGX) / (scale peak))";

namespace {
constexpr float kPi = conv::kPi;

// The GGX lobe's peak f_s cos over the plane of incidence (where an isotropic lobe's maximum lies),
// in double: a grid of 720 steps, then golden-section search about its best step.
double lobePeak(double roughness, double theta) {
  const double alpha = ggx::alphaFromRoughness(roughness);
  const glm::dvec3 n(0, 0, 1), v(std::sin(theta), 0, std::cos(theta));
  auto f = [&](double phi) {
    const glm::dvec3 w(std::sin(phi), 0, std::cos(phi));
    return ggx::ggxSpecular(n, v, w, glm::dvec3(1.0), alpha).x * w.z;
  };
  constexpr int kSteps = 720;
  const double h = conv::kPiD / kSteps;
  int best = 0;
  for (int k = 1; k <= kSteps; ++k)
    if (f(-0.5 * conv::kPiD + k * h) > f(-0.5 * conv::kPiD + best * h)) best = k;
  double lo = -0.5 * conv::kPiD + (best - 1) * h, hi = lo + 2.0 * h;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (f(a) < f(b)) lo = a;
    else hi = b;
  }
  return f(0.5 * (lo + hi));
}
}  // namespace

Precomputed precompute(const Environment&, const ParamValues& p) {
  shadelab::ltc::TableTextures tables = shadelab::ltc::loadTableTextures(p);
  Precomputed pre;
  pre.textures["u_ltcMatrix"] = std::move(tables.matrix);
  pre.textures["u_ltcAmplitude"] = std::move(tables.amplitude);
  pre.floats["u_lobePeak"] = float(lobePeak(p.real("roughness"), p.real("view_angle") * conv::kPiD / 180.0));
  return pre;
}

// GGX's f_s cos at w (F = 1), the frame's n = +z, v in the x-z plane at n.v.
float ltcLobeGgx(glm::vec3 w, glm::vec3 v, float alpha) {
  return ggx::ggxSpecular(glm::vec3(0, 0, 1), v, w, glm::vec3(1.0f), alpha).x * std::max(w.z, 0.0f);
}

// The fitted lobe A D(w): the clamped cosine at M^-1 w, times the transform's Jacobian.
float ltcLobeFitted(glm::vec3 w, const glm::mat3& inv, float amplitude) {
  const glm::vec3 wo = inv * w;
  const float len = glm::length(wo);
  if (!(len > 0.0f)) return 0.0f;
  return amplitude * std::max(wo.z / len, 0.0f) / kPi * std::fabs(glm::determinant(inv)) / (len * len * len);
}

// The `show` choice (GLSL: SHOW_* of technique/choices.glsl).
enum class Show { Ggx, Ltc, Cosine, Difference };

glm::vec3 ltcLobe(const Texture2D& matrix, const Texture2D& amplitude, glm::vec3 w, float roughness, float viewAngle,
                  Show show, float range, float errorScale, float peak) {
  const float theta = viewAngle * (kPi / 180.0f);
  if (show == Show::Cosine) return divergingColor(std::max(w.z, 0.0f) / range);
  const glm::vec3 v(std::sin(theta), 0.0f, std::cos(theta));
  const float ggxValue = ltcLobeGgx(w, v, ggx::alphaFromRoughness(roughness));
  if (show == Show::Ggx) return divergingColor(ggxValue / (range * peak));
  glm::vec3 dnf;
  const glm::mat3 inv = shadelab::ltc::ltcLookup(matrix, amplitude, roughness, v.z, dnf);
  const float fitted = ltcLobeFitted(w, inv, dnf.y);
  if (show == Show::Ltc) return divergingColor(fitted / (range * peak));
  return divergingColor((fitted - ggxValue) / (errorScale * peak));
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* matrix = &in.pre.texture("u_ltcMatrix");
  const Texture2D* amplitude = &in.pre.texture("u_ltcAmplitude");
  const float roughness = in.params.real("roughness"), viewAngle = in.params.real("view_angle");
  const float range = in.params.real("range"), errorScale = in.params.real("error_scale"), peak = in.pre.real("u_lobePeak");
  const Show show = in.params.choiceAs<Show>(
      "show", {{"ggx", Show::Ggx}, {"ltc", Show::Ltc}, {"cosine", Show::Cosine}, {"difference", Show::Difference}});
  return [=](const Surface& s) {
    return ltcLobe(*matrix, *amplitude, s.normal, roughness, viewAngle, show, range, errorScale, peak);
  };
}

namespace {
// ltc-lobe: a bilinear lookup in the LTC table and GGX's lobe in float, through the colour map.
// Measured over the object at 96x54, every branch, osmesa and egl alike: relative RMSE at most
// 4.9e-6, p99 1.0e-5 (roughness 1); 20x and 10x under it, and a shader 1% off fails.
constexpr Tolerance kLobeTolerance{1e-4f, 1e-3f,
    "a table lookup and GGX's lobe in float through a colour map (measured 4.9e-6 RMS, p99 1.0e-5 over the object)",
    1e-4f};
}  // namespace

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ltc-lobe",
      .family = "inspect",
      .summary = "The lobe LTC fits over the hemisphere of directions (the sphere's normals, n = +Z): GGX's, the lab's fitted LTC, the clamped cosine it transforms, or their difference",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = concat({{P::real("roughness", 0.5f, 0.05, 1, "", "r, GGX's perceptual roughness (alpha = r^2)"),
                         P::real("view_angle", 60.0f, 0, 89, "deg", "theta_v, the view's angle from n (the viewer towards +X)"),
                         P::choice("show", {"ggx", "ltc", "cosine", "difference"}, 1,
                                   "GGX's f_s cos (F = 1) | the fitted A D(w) | the clamped cosine D_o before the transform | "
                                   "LTC - GGX, blue < 0 < red").shading(),
                         P::real("range", 1.0f, 0.01, 100, "", "the colour map's top, in GGX lobe peaks (the cosine: in its own peak 1/pi)").shading(),
                         P::real("error_scale", 0.1f, 1e-4, 1, "", "show = difference: the colour range, +- this many GGX lobe peaks").shading()},
                        shadelab::ltc::tableParams()}),
      .precompute = precompute,
      .glsl = "inspect/ltc_lobe.glsl",
      .cpu = cpuTwin,
      .tolerance = kLobeTolerance,
      .environment = EnvironmentUse::never()};
}

}  // namespace shadelab::twin::ltc_lobe
