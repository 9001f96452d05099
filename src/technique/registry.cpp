#include "technique/registry.h"

#include "core/error.h"

namespace shadelab {

// Each technique's twin lives in src/<family>/<name>.cpp beside glsl/<family>/<name>.glsl.
#define SHADELAB_TECHNIQUE(ns)                 \
  namespace twin::ns {                   \
  extern const char* const kFormula;           \
  CpuShader cpuTwin(const ShadeInputs&);       \
  CpuShader reference(const ShadeInputs&);     \
  Precomputed precompute(const Environment&, const ParamValues&); \
  }
SHADELAB_TECHNIQUE(equirect_mirror)
SHADELAB_TECHNIQUE(lambert_directional)
SHADELAB_TECHNIQUE(irradiance_map)
SHADELAB_TECHNIQUE(sh_irradiance)
SHADELAB_TECHNIQUE(hemisphere_exact)
SHADELAB_TECHNIQUE(hemisphere_sine)
SHADELAB_TECHNIQUE(ambient_cube)
SHADELAB_TECHNIQUE(constant_ambient)
SHADELAB_TECHNIQUE(ambient_reflectance)
#undef SHADELAB_TECHNIQUE

namespace {
using P = ParamSpec;
namespace t = twin;

// Named GPU-vs-CPU tolerances (see tests/test_pixel_diff.cpp, which also proves each one
// catches a shader that is 3% off).
constexpr Tolerance kTexturedTolerance{1e-3f, 1e-3f,
    "texture filtering: llvmpipe's LOD and bilinear weights are fixed-point (measured 1.6e-4 on city)"};
constexpr Tolerance kAnalyticTolerance{5e-4f, 1e-3f,
    "float maths only: ulp-level differences, a pixel of silhouette (measured 7e-5 on city)"};

constexpr Tolerance kShTolerance{5e-4f, 1e-3f,
    "float sums of up to 100 SH terms in the same order on both paths (measured 7e-5 on city, background included)"};
const std::vector<ParamSpec> kHemisphereParams = {
    P::color("sky_radiance", {1.0f, 1.0f, 1.0f}, 0, 1e6, "W/(m^2 sr)", "L_sky, used when from_env is false"),
    P::color("ground_radiance", {0.3f, 0.3f, 0.3f}, 0, 1e6, "W/(m^2 sr)", "L_ground, used when from_env is false"),
    P::flag("from_env", true, "L_sky, L_ground = mean radiance of the environment's upper, lower hemisphere")};

}  // namespace

const std::vector<Technique>& techniques() {
  static const std::vector<Technique> table = {
      // name, family, summary, formula, quantity, parameters, precompute, shader, CPU twin, tolerance
      {"equirect-mirror", "reflection", "Mirror reflection looked up in the equirectangular environment", t::equirect_mirror::kFormula, Quantity::Radiance, {P::color("reflectance", {1, 1, 1}, 0, 1, "", "mirror reflectance F0 per channel"), P::flag("filtered", true, "mip-mapped lookup with LOD from ray differentials (false: level 0, aliasing)")}, nullptr, "reflection/equirect_mirror.glsl", t::equirect_mirror::cpuTwin, kTexturedTolerance},
      {"lambert-directional", "lighting", "One directional light on a Lambert surface, plus constant ambient", t::lambert_directional::kFormula, Quantity::Radiance, {P::color("albedo", {0.6f, 0.6f, 0.6f}, 0, 1, "", "diffuse reflectance rho"), P::direction("light_direction", {0.5f, 1.0f, 0.6f}, "towards the light (normalised)"), P::color("light_irradiance", {2.5f, 2.4f, 2.2f}, 0, 1e6, "W/m^2", "E_L, irradiance on a surface facing the light"), P::color("ambient_reflectance", {0.6f, 0.6f, 0.6f}, 0, 1, "", "c_amb, the material's ambient colour (Lambert: R_A = albedo)"), P::color("ambient_radiance", {0.1f, 0.1f, 0.1f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when ambient_from_env is false"), P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)")}, t::lambert_directional::precompute, "lighting/lambert_directional.glsl", t::lambert_directional::cpuTwin, kAnalyticTolerance},
      {"irradiance-map", "irradiance", "Lat-long irradiance map of the environment, looked up by the normal", t::irradiance_map::kFormula, Quantity::Irradiance, {P::integer("height", 32, 4, 256, "texels", "map height (width is twice it)"), P::integer("method", 2, 0, 2, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order, 2 brute force over a source of source_height rows"), P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order"), P::integer("source_height", 32, 2, 4096, "texels", "method 2: the source reduced to about this many rows, each block one point light at its flux centroid")}, t::irradiance_map::precompute, "irradiance/irradiance_map.glsl", t::irradiance_map::cpuTwin, kTexturedTolerance, t::irradiance_map::reference},
      {"sh-irradiance", "irradiance", "Spherical-harmonic irradiance (R&H 2001), any order, windowed", t::sh_irradiance::kFormula, Quantity::Irradiance, {P::integer("order", 3, 1, 10, "bands", "bands 0..order-1; 3 = SH9 through the R&H n^T M n form"), P::integer("window", 0, 0, 2, "", "against ringing (Sloan 2008): 0 none, 1 Hann, 2 Lanczos"), P::flag("clamp_negative", false, "clamp policy: E = max(E, 0) where ringing makes it negative")}, t::sh_irradiance::precompute, "irradiance/sh_irradiance.glsl", t::sh_irradiance::cpuTwin, kShTolerance, t::sh_irradiance::reference},
      {"hemisphere-exact", "irradiance", "Uniform sky over uniform ground, exact irradiance", t::hemisphere_exact::kFormula, Quantity::Irradiance, kHemisphereParams, t::hemisphere_exact::precompute, "irradiance/hemisphere_exact.glsl", t::hemisphere_exact::cpuTwin, kAnalyticTolerance, t::hemisphere_exact::reference},
      {"hemisphere-sine", "irradiance", "Hemisphere lighting, the Orange Book's sine blend", t::hemisphere_sine::kFormula, Quantity::Irradiance, kHemisphereParams, t::hemisphere_sine::precompute, "irradiance/hemisphere_sine.glsl", t::hemisphere_sine::cpuTwin, kAnalyticTolerance, t::hemisphere_sine::reference},
      {"ambient-cube", "irradiance", "Valve's ambient cube: six colours along +-x, +-y, +-z", t::ambient_cube::kFormula, Quantity::Irradiance, {}, t::ambient_cube::precompute, "irradiance/ambient_cube.glsl", t::ambient_cube::cpuTwin, kAnalyticTolerance, t::ambient_cube::reference},
      {"constant-ambient", "irradiance", "Constant ambient irradiance pi L_A", t::constant_ambient::kFormula, Quantity::Irradiance, {P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when from_env is false"), P::flag("from_env", true, "L_A = the environment's mean radiance (precomputed)")}, t::constant_ambient::precompute, "irradiance/constant_ambient.glsl", t::constant_ambient::cpuTwin, kAnalyticTolerance, t::constant_ambient::reference},
      {"ambient-reflectance", "irradiance", "View-dependent ambient: R_A(v) L_A for Lambert, Phong, Blinn-Phong (table)", t::ambient_reflectance::kFormula, Quantity::Radiance, {P::integer("brdf", 2, 0, 2, "", "0 Lambert, 1 normalised Phong, 2 normalised Blinn-Phong"), P::color("diffuse", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_d"), P::color("specular", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_s, the specular lobe's albedo at normal incidence"), P::real("exponent", 32.0f, 0, 4096, "", "Phong / Blinn-Phong exponent s"), P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)"), P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A when ambient_from_env is false")}, t::ambient_reflectance::precompute, "irradiance/ambient_reflectance.glsl", t::ambient_reflectance::cpuTwin, kTexturedTolerance, t::ambient_reflectance::reference},
  };
  return table;
}

const Technique& findTechnique(const std::string& name) {
  std::string known;
  for (const Technique& t : techniques()) {
    if (t.name == name) return t;
    known += (known.empty() ? "" : ", ") + t.name;
  }
  throw Error("unknown technique '" + name + "' (known: " + known + ")");
}

}  // namespace shadelab
