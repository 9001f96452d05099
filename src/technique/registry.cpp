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
SHADELAB_TECHNIQUE(cube_mirror)
SHADELAB_TECHNIQUE(isocube_mirror)
SHADELAB_TECHNIQUE(paraboloid_mirror)
SHADELAB_TECHNIQUE(octahedral_mirror)
SHADELAB_TECHNIQUE(octahedral_ea_mirror)
SHADELAB_TECHNIQUE(sinusoidal_mirror)
SHADELAB_TECHNIQUE(spheremap_mirror)
SHADELAB_TECHNIQUE(texel_density)
SHADELAB_TECHNIQUE(lambert)
SHADELAB_TECHNIQUE(phong)
SHADELAB_TECHNIQUE(blinn_phong)
SHADELAB_TECHNIQUE(light_vector)
SHADELAB_TECHNIQUE(wrap_lighting)
SHADELAB_TECHNIQUE(sphere_light_seed)
SHADELAB_TECHNIQUE(sphere_light_exact)
SHADELAB_TECHNIQUE(irradiance_map)
SHADELAB_TECHNIQUE(irradiance_cube)
SHADELAB_TECHNIQUE(irradiance_octahedral)
SHADELAB_TECHNIQUE(sh_irradiance)
SHADELAB_TECHNIQUE(hemisphere_exact)
SHADELAB_TECHNIQUE(hemisphere_sine)
SHADELAB_TECHNIQUE(ambient_cube)
SHADELAB_TECHNIQUE(constant_ambient)
SHADELAB_TECHNIQUE(ambient_reflectance)
SHADELAB_TECHNIQUE(glossy_cube)
SHADELAB_TECHNIQUE(glossy_map)
SHADELAB_TECHNIQUE(sh_basis)
SHADELAB_TECHNIQUE(matcap)
SHADELAB_TECHNIQUE(zh3)
SHADELAB_TECHNIQUE(l1_nonlinear)
SHADELAB_TECHNIQUE(ambient_dice)
SHADELAB_TECHNIQUE(spherical_gaussians)
SHADELAB_TECHNIQUE(ggx)
SHADELAB_TECHNIQUE(ggx_split_sum)
SHADELAB_TECHNIQUE(dfg_table)
SHADELAB_TECHNIQUE(ltc)
SHADELAB_TECHNIQUE(representative_point)
SHADELAB_TECHNIQUE(polygon_light_exact)
SHADELAB_TECHNIQUE(ltc_lobe)
#undef SHADELAB_TECHNIQUE
namespace twin::sh_basis {
CpuShader valueTwin(const ShadeInputs&);
}

namespace {
using P = ParamSpec;
namespace t = twin;

// Named GPU-vs-CPU tolerances (see tests/test_pixel_diff.cpp, which also proves each one
// catches a shader that is 3% off).
constexpr Tolerance kTexturedTolerance{1e-3f, 1e-3f,
    "texture filtering: llvmpipe's LOD and bilinear weights are fixed-point (measured 1.6e-4 on city)",
    5e-4f};  // p99 relative over the object: measured up to 6e-5 (sinusoidal-mirror, city, 160x90)

// Reflectance and footprint filtering, for every mirror (reflection/mirror_common.h: MirrorFilter). The
// filter sweep shows, at the default size, how much of the error is the filter's.
std::vector<ParamSpec> mirrorFilterParams() {
  return {P::color("reflectance", {1, 1, 1}, 0, 1, "", "mirror reflectance F0 per channel"),
          P::choice("filter", {"none", "trilinear", "anisotropic", "supersample"}, 1,
                    "over the pixel's footprint: none (level 0, aliasing), trilinear (isotropic mip LOD from the "
                    "footprint), anisotropic (taps lookups along its major axis, GL's rule), supersample (taps x taps rays)")
              .sweeping({0, 2, 3}),
          P::integer("taps", 4, 1, 16, "", "anisotropic: lookups along the major axis; supersample: rays per side")};
}

// Explicit anisotropic taps (reflection/mirror_common.h) along the footprint's major axis: where the
// two axes are nearly equal the GPU's derivatives and the twin's ray differentials pick the axis
// differently, and a few pixels differ by up to 16% (measured 4 to 5 of 3852 object pixels over
// 2%, 160x90, on city and studio: octahedral-ea, isocube and sphere-map mirrors).
const BranchTolerance kAnisotropicMirrorTolerance{"filter", "anisotropic", {1e-3f, 3e-3f,
    "anisotropic taps: the major axis picked differently where the axes are nearly equal (measured 1.3e-3 of the pixels over 2%)",
    5e-4f}};

// Parameters every map mirror has.
std::vector<ParamSpec> mirrorParams(int size, std::vector<ParamSpec> extra = {}) {
  std::vector<ParamSpec> p = mirrorFilterParams();
  p.push_back(P::integer("size", size, 4, 2048, "texels", "map resolution: face side, or the map's height")
                  .sweeping({16, 32, 64, 128, 256, 512}));
  p.insert(p.end(), extra.begin(), extra.end());
  return p;
}
constexpr Tolerance kAnalyticTolerance{5e-4f, 1e-3f,
    "float maths only: ulp-level differences, a pixel of silhouette (measured 7e-5 on city)",
    2e-4f};  // p99 relative over the object: measured up to 2.4e-5 (light-vector, city, 160x90)
// Snyder's sphere irradiance near the terminator is a difference of nearly equal terms (E is
// O(eps^1.5) from O(eps^0.5) terms), so float rounding on the two paths differs most where E is
// small: p99 relative measured 2.5e-4 over the object at 320x180 with a light 0.3 m off the
// surface (tests/test_lessons_lights.cpp), against 2.4e-5 elsewhere.
constexpr Tolerance kTerminatorTolerance{5e-4f, 1e-3f,
    "Snyder's form cancels near the terminator: float rounding differs most where E is small (p99 measured 2.5e-4)",
    6e-4f};

// Lambert's edge sum where the horizon leaves a sliver of a light: its O(1) terms cancel to a small
// E, so float rounding is a larger share of it there. p99 relative over the object measured 2.3e-4
// GL against twin (GL and twin each 2e-4 against the double form) on the sphere under the branch
// cases' area rig at 96x54, 9e-6 under the hard rig, RMS at most 5e-6; acos in place of atan2
// reads 5.9e-4 (tests/test_polygon_light_exact.cpp).
constexpr Tolerance kPolygonSliverTolerance{5e-4f, 1e-3f,
    "Lambert's edge sum cancels where the horizon leaves a sliver of a light (p99 measured 2.3e-4, GL and twin alike against double)",
    4e-4f};

// The BRDF rows' material: albedo, specular lobe, ambient (RTR 4th ed. §10.6).
std::vector<ParamSpec> brdfParams(bool specular, float exponent) {
  std::vector<ParamSpec> p{P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho")};
  if (specular) {
    p.push_back(P::color("specular", {0.3f, 0.3f, 0.3f}, 0, 1, "", "rho_s, the specular lobe's reflectance at normal incidence"));
    // Swept for the chart "BRDFs under area lights": the point-light error grows with the lobe's sharpness.
    p.push_back(P::real("exponent", exponent, 1, 10000, "", "s, the lobe's exponent (sharper when larger)")
                    .sweepingMaterial({8.0f, 32.0f, 128.0f, 512.0f}));
  }
  p.push_back(P::color("ambient_reflectance", {0.5f, 0.5f, 0.5f}, 0, 1, "", "c_amb, the material's ambient colour"));
  p.push_back(P::color("ambient_radiance", {0.03f, 0.03f, 0.03f}, 0, 1e6, "W/(m^2 sr)", "L_A, the constant ambient radiance"));
  return p;
}
constexpr Tolerance kShTolerance{5e-4f, 1e-3f,
    "float sums of up to 100 SH terms in the same order on both paths (measured 7e-5 on city, background included)",
    2e-4f};  // p99 relative over the object: measured 1.8e-6 (sh-irradiance, city, 160x90)
// pow(n.h, s) at the top of the exponent's range: one float ulp of n.h near 1 (6e-8) moves the lobe
// by s x 6e-8 = 6e-4 relative, and llvmpipe's pow is exp2(s log2 x). Measured 4.7e-4 over the object
// (96x54, city, the default rig) against kAnalyticTolerance's 5e-4; s = 32 to 128 stay at 4e-5.
const BranchTolerance kSharpBlinnPhongTolerance{"exponent", "10000", {2e-3f, 1e-3f,
    "pow(n.h, 1e4) in float: an ulp of n.h near 1 is 6e-4 of the lobe (measured 4.7e-4 over the object)"}};
// A bilinear lookup in a smooth table (ambient-reflectance's 32x32): measured 3e-7 over the object;
// the frame's 8e-5 (320x180 to 1280x720) is the background's environment lookup. Tight enough that
// a lookup 1% of a texel off (2.8e-4 over the object) fails.
constexpr Tolerance kTableTolerance{2e-4f, 1e-3f,
    "bilinear lookup in a smooth table: measured 3e-7 over the object, 8e-5 over the frame (the background's environment lookup)"};
// ltc-lobe: a bilinear lookup in the LTC table and GGX's lobe in float, through the colour map.
// Measured over the object at 96x54, every branch, osmesa and egl alike: relative RMSE at most
// 4.9e-6, p99 1.0e-5 (roughness 1); 20x and 10x under it, and a shader 1% off fails.
constexpr Tolerance kLobeTolerance{1e-4f, 1e-3f,
    "a table lookup and GGX's lobe in float through a colour map (measured 4.9e-6 RMS, p99 1.0e-5 over the object)",
    1e-4f};
const std::vector<ParamSpec> kHemisphereParams = {
    P::color("sky_radiance", {1.0f, 1.0f, 1.0f}, 0, 1e6, "W/(m^2 sr)", "L_sky, used when from_env is false"),
    P::color("ground_radiance", {0.3f, 0.3f, 0.3f}, 0, 1e6, "W/(m^2 sr)", "L_ground, used when from_env is false"),
    P::flag("from_env", true, "L_sky, L_ground = mean radiance of the environment's upper, lower hemisphere")};

// Both glossy chains: the lobe (reflectance, exponent, its shape), and the chain's levels
// (sizeHelp: what `size` is in that layout).
std::vector<ParamSpec> glossyLobeParams() {
  return {P::color("reflectance", {1, 1, 1}, 0, 1, "", "specular reflectance F0 per channel").shading(),
          P::real("exponent", 64, 1, 1e5, "", "lobe exponent e (Phong cos^e; Gauss sigma = 1/sqrt(e) rad); mip = 1 + 0.5 log2(e_1 / e)").shading(),
          P::choice("lobe", {"gauss", "phong"}, 1, "lobe of the chain and the reference")};
}
std::vector<ParamSpec> glossyChainParams(const char* sizeHelp) {
  return {P::integer("size", 128, 8, 1024, "texels", sizeHelp).sweeping({64, 256}),
          P::integer("levels", 7, 2, 11, "", "levels in the chain, at most log2(size) + 1 (when not given: 7, or as many as size holds)"),
          P::real("top_exponent", 1, 0.01, 1e4, "", "exponent of the last level; level k has e_top 4^(levels-1-k)")};
}
std::vector<ParamSpec> concat(std::vector<std::vector<ParamSpec>> groups) {
  std::vector<ParamSpec> all;
  for (auto& g : groups) all.insert(all.end(), g.begin(), g.end());
  return all;
}

// The report's questions (technique.h: Question), one chart each.
constexpr Question kMirrorQuestion{"reflection", "mirror reflection: which map and what size", "display_rmse"};
constexpr Question kGlossyQuestion{"glossy", "glossy reflection at exponent e = {exponent}: which chain and what size",
                                   "display_rmse"};
constexpr Question kIrradianceQuestion{"irradiance", "irradiance from the environment: which representation", "rel_rmse"};
constexpr Question kAmbientReflectanceQuestion{
    "ambient-reflectance", "view-dependent ambient R_A(v) L_A: the table against integration, by exponent", "display_rmse"};
constexpr Question kSphereLightsQuestion{
    "sphere-lights", "irradiance from sphere lights: the seed's formula, the exact form, point lights, light vector, wrap",
    "rel_rmse"};
constexpr Question kBrdfLightsQuestion{"brdf-lights", "BRDFs under area lights: the point-light error, by exponent",
                                       "display_rmse"};
constexpr Question kSplitSumQuestion{"split-sum", "glossy environment light: where the split-sum's error comes from",
                                     "rel_rmse"};
// Specular from rect, polygon, disc and sphere lights: LTC (horizon choices, table size and
// precision), the representative point, the point light, on one display-error axis.
constexpr Question kAreaSpecularQuestion{"area-specular", "specular from area lights: which approximation", "display_rmse"};

// The LTC rows' material and choices (lighting/ltc.cpp).
std::vector<ParamSpec> ltcParams() {
  return {P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho (Lambert)"),
          P::color("f0", {0.04f, 0.04f, 0.04f}, 0, 1, "", "F0, the specular reflectance at normal incidence (Schlick)"),
          P::real("roughness", 0.3f, 0, 1, "", "r, GGX's perceptual roughness (alpha = r^2)").sweepingMaterial({0.05f, 0.15f, 0.5f, 1.0f}),
          P::choice("horizon", {"clip", "sphere-table", "sphere-analytic"}, 0,
                    "the polygon clipped to the horizon (exact), or unclipped and its vector form factor taken for a "
                    "sphere's: tabulated from Snyder's form, or three.js's fit max((l^2 + F.z)/(l + 1), 0)"),
          P::choice("table_size", {"32", "64"}, 1, "the fitted table's side (media/ltc/ggx-<n>)"),
          P::choice("precision", {"float", "half"}, 0, "the table as stored: 32-bit or half floats"),
          P::integer("disc_sides", 12, 3, 16, "", "a disc light as the regular polygon of its area with this many sides"),
          P::color("ambient_reflectance", {0.5f, 0.5f, 0.5f}, 0, 1, "", "c_amb, the material's ambient colour"),
          P::color("ambient_radiance", {0.03f, 0.03f, 0.03f}, 0, 1e6, "W/(m^2 sr)", "L_A, the constant ambient radiance")};
}

}  // namespace

// The environment behind the object: one trilinear lookup per pixel, llvmpipe's LOD and bilinear
// weights fixed-point as for the mirrors; p99 relative over the background measured 6.6e-4 at
// 240x135 and 6.1e-4 at 320x180 (city, turned 30 deg), where its sharp detail meets the
// rounding of the LOD.
constexpr Tolerance kBackgroundTolerance{1e-3f, 1e-3f,
    "the environment behind the object: one trilinear lookup, llvmpipe's LOD fixed-point (p99 measured 6.6e-4)",
    1.5e-3f};
const Tolerance& backgroundTolerance() { return kBackgroundTolerance; }

const std::vector<Technique>& techniques() {
  static const std::vector<Technique> table = {
      {.name = "equirect-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection looked up in the equirectangular environment",
       .formula = t::equirect_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorFilterParams(),
       .glsl = "reflection/equirect_mirror.glsl",
       .cpu = t::equirect_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::equirect_mirror::reference,
       .readsEnvironmentMap = true,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "lambert-directional",
       .family = "lighting",
       .summary = "One directional light on a Lambert surface, plus constant ambient",
       .formula = t::lambert_directional::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::color("albedo", {0.6f, 0.6f, 0.6f}, 0, 1, "", "diffuse reflectance rho"),
                  P::direction("light_direction", {0.5f, 1.0f, 0.6f}, "towards the light (normalised)"),
                  P::color("light_irradiance", {2.5f, 2.4f, 2.2f}, 0, 1e6, "W/m^2", "E_L, irradiance on a surface facing the light"),
                  P::color("ambient_reflectance", {0.6f, 0.6f, 0.6f}, 0, 1, "", "c_amb, the material's ambient colour (Lambert: R_A = albedo)"),
                  P::color("ambient_radiance", {0.1f, 0.1f, 0.1f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when ambient_from_env is false"),
                  P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)")},
       .precompute = t::lambert_directional::precompute,
       .glsl = "lighting/lambert_directional.glsl",
       .cpu = t::lambert_directional::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .environment = EnvironmentUse::whenFlag("ambient_from_env")},
      {.name = "cube-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from a cube map (GL cube texture, seamless)",
       .formula = t::cube_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(256),
       .precompute = t::cube_mirror::precompute,
       .glsl = "reflection/cube_mirror.glsl",
       .cpu = t::cube_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::cube_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "isocube-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from an equal-area isocube, through the cube hardware",
       .formula = t::isocube_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(256),
       .precompute = t::isocube_mirror::precompute,
       .glsl = "reflection/isocube_mirror.glsl",
       .cpu = t::isocube_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::isocube_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "paraboloid-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from a dual paraboloid map",
       .formula = t::paraboloid_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(256),
       .precompute = t::paraboloid_mirror::precompute,
       .glsl = "reflection/paraboloid_mirror.glsl",
       .cpu = t::paraboloid_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::paraboloid_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "octahedral-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from an octahedral map",
       .formula = t::octahedral_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(512),
       .precompute = t::octahedral_mirror::precompute,
       .glsl = "reflection/octahedral_mirror.glsl",
       .cpu = t::octahedral_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::octahedral_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "octahedral-ea-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from an equal-area octahedral map",
       .formula = t::octahedral_ea_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(512),
       .precompute = t::octahedral_ea_mirror::precompute,
       .glsl = "reflection/octahedral_ea_mirror.glsl",
       .cpu = t::octahedral_ea_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::octahedral_ea_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "sinusoidal-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from a sinusoidal equal-area map",
       .formula = t::sinusoidal_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(512),
       .precompute = t::sinusoidal_mirror::precompute,
       .glsl = "reflection/sinusoidal_mirror.glsl",
       .cpu = t::sinusoidal_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::sinusoidal_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "spheremap-mirror",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Mirror reflection from a sphere map made for one view (view dependent)",
       .formula = t::spheremap_mirror::kFormula,
       .quantity = Quantity::Radiance,
       .params = mirrorParams(512, {P::direction("view", {0, 0, -1}, "the view the sphere map is made for (its camera's direction)")}),
       .precompute = t::spheremap_mirror::precompute,
       .glsl = "reflection/spheremap_mirror.glsl",
       .cpu = t::spheremap_mirror::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::spheremap_mirror::reference,
       .branchTolerances = {kAnisotropicMirrorTolerance}},
      {.name = "texel-density",
       .family = "inspect",
       .summary = "Where a map spends its texels: solid angle per texel on the sphere, as a heatmap",
       .formula = t::texel_density::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::choice("map", {"equirect", "sinusoidal", "spheremap", "cube", "isocube", "paraboloid", "octahedral", "octahedral-ea"}, 3, "the map whose texel density is shown (blue: large texels, red: small)")},
       .glsl = "inspect/texel_density.glsl",
       .cpu = t::texel_density::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .environment = EnvironmentUse::never()},
      // The scene's lights ([[lights]], src/scene/lights.h); references integrate each light's visible solid angle.
      {.name = "lambert",
       .family = "lighting",
       .question = kBrdfLightsQuestion,
       .summary = "Lambert surface under the scene's lights (each at its centre), plus ambient",
       .formula = t::lambert::kFormula,
       .quantity = Quantity::Radiance,
       .params = brdfParams(false, 0),
       .glsl = "lighting/lambert.glsl",
       .cpu = t::lambert::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::lambert::reference,
       .environment = EnvironmentUse::never()},
      {.name = "phong",
       .family = "lighting",
       .question = kBrdfLightsQuestion,
       .summary = "Normalised Phong (diffuse + lobe) under the scene's lights, plus ambient",
       .formula = t::phong::kFormula,
       .quantity = Quantity::Radiance,
       .params = brdfParams(true, 32),
       .glsl = "lighting/phong.glsl",
       .cpu = t::phong::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::phong::reference,
       .environment = EnvironmentUse::never()},
      {.name = "blinn-phong",
       .family = "lighting",
       .question = kBrdfLightsQuestion,
       .summary = "Normalised Blinn-Phong (diffuse + lobe) under the scene's lights, plus ambient",
       .formula = t::blinn_phong::kFormula,
       .quantity = Quantity::Radiance,
       .params = brdfParams(true, 128),
       .glsl = "lighting/blinn_phong.glsl",
       .cpu = t::blinn_phong::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::blinn_phong::reference,
       .branchTolerances = {kSharpBlinnPhongTolerance},
       .environment = EnvironmentUse::never()},
      {.name = "light-vector",
       .family = "lighting",
       .question = kSphereLightsQuestion,
       .summary = "All lights reduced to one light vector e(p) per point, E = n.e",
       .formula = t::light_vector::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::flag("per_channel", true, "one vector per colour channel (false: one luminance-weighted vector and a colour)").sweeping({false})},
       .glsl = "lighting/light_vector.glsl",
       .cpu = t::light_vector::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::light_vector::reference,
       .environment = EnvironmentUse::never()},
      {.name = "wrap-lighting",
       .family = "lighting",
       .question = kSphereLightsQuestion,
       .summary = "Wrap lighting: the cosine wrapped past the terminator by c_wrap",
       .formula = t::wrap_lighting::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::real("c_wrap", 0.5f, -0.999, 1, "", "how far light wraps past the terminator (0: Lambert; must be > -1)").sweeping({0.0f, 0.25f, 1.0f})},
       .glsl = "lighting/wrap_lighting.glsl",
       .cpu = t::wrap_lighting::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::wrap_lighting::reference,
       .environment = EnvironmentUse::never()},
      {.name = "sphere-light-seed",
       .family = "lighting",
       .question = kSphereLightsQuestion,
       .summary = "Sphere lights as points: E = pi r^2/d^2 L cos (wrong near the horizon)",
       .formula = t::sphere_light_seed::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {},
       .glsl = "lighting/sphere_light_seed.glsl",
       .cpu = t::sphere_light_seed::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::sphere_light_seed::reference,
       .environment = EnvironmentUse::never(),
       .lights = LightUse::only({LightKind::Sphere})},
      {.name = "sphere-light-exact",
       .family = "lighting",
       .question = kSphereLightsQuestion,
       .summary = "Sphere lights, exact horizon-clipped irradiance (Snyder 1996)",
       .formula = t::sphere_light_exact::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {},
       .glsl = "lighting/sphere_light_exact.glsl",
       .cpu = t::sphere_light_exact::cpuTwin,
       .tolerance = kTerminatorTolerance,
       .reference = t::sphere_light_exact::reference,
       .environment = EnvironmentUse::never(),
       .lights = LightUse::only({LightKind::Sphere})},
      {.name = "irradiance-map",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Lat-long irradiance map of the environment, looked up by the normal",
       .formula = t::irradiance_map::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::integer("height", 32, 4, 256, "texels", "map height (width is twice it)").sweeping({8, 16, 64}),
                  P::integer("method", 2, 0, 2, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order, 2 brute force over a source of source_height rows"),
                  P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order").sweepingWith({8, 12, 16}, "method", 1),
                  P::integer("source_height", 32, 2, 4096, "texels", "method 2: the source reduced to about this many rows, each block one point light at its flux centroid")
                      .sweepingWith({32, 64, 128}, "method", 2)},
       .precompute = t::irradiance_map::precompute,
       .glsl = "irradiance/irradiance_map.glsl",
       .cpu = t::irradiance_map::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::irradiance_map::reference},
      {.name = "irradiance-cube",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Irradiance cube (6 x n^2) of the environment, looked up by the normal with seamless filtering",
       .formula = t::irradiance_cube::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::integer("size", 16, 2, 256, "texels", "face side n (6 n^2 texels)").sweeping({4, 8, 32}),
                  P::integer("method", 1, 0, 1, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order"),
                  P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order")},
       .precompute = t::irradiance_cube::precompute,
       .glsl = "irradiance/irradiance_cube.glsl",
       .cpu = t::irradiance_cube::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::irradiance_cube::reference},
      {.name = "sh-irradiance",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Spherical-harmonic irradiance (R&H 2001), any order, windowed (deringed: Sloan 2017); 27 floats at order 3 (3 order^2)",
       .formula = t::sh_irradiance::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::integer("order", 3, 1, 10, "bands", "bands 0..order-1; 3 = SH9 through the R&H n^T M n form").sweeping({1, 2, 4, 5, 6, 7, 8}),
                  P::integer("window", 0, 0, 3, "", "against ringing: 0 none, 1 Hann, 2 Lanczos (Sloan 2008), 3 deringed (Sloan 2017: the smallest Laplacian window that keeps E >= 0)").sweeping({1, 2, 3}),
                  P::flag("clamp_negative", false, "clamp policy: E = max(E, 0) where ringing makes it negative")},
       .precompute = t::sh_irradiance::precompute,
       .glsl = "irradiance/sh_irradiance.glsl",
       .cpu = t::sh_irradiance::cpuTwin,
       .tolerance = kShTolerance,
       .reference = t::sh_irradiance::reference},
      {.name = "hemisphere-exact",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Uniform sky over uniform ground, exact irradiance; 6 floats",
       .formula = t::hemisphere_exact::kFormula,
       .quantity = Quantity::Irradiance,
       .params = kHemisphereParams,
       .precompute = t::hemisphere_exact::precompute,
       .glsl = "irradiance/hemisphere_exact.glsl",
       .cpu = t::hemisphere_exact::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::hemisphere_exact::reference,
       .environment = EnvironmentUse::whenFlag("from_env")},
      {.name = "hemisphere-sine",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Hemisphere lighting, the Orange Book's sine blend; 6 floats",
       .formula = t::hemisphere_sine::kFormula,
       .quantity = Quantity::Irradiance,
       .params = kHemisphereParams,
       .precompute = t::hemisphere_sine::precompute,
       .glsl = "irradiance/hemisphere_sine.glsl",
       .cpu = t::hemisphere_sine::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::hemisphere_sine::reference,
       .environment = EnvironmentUse::whenFlag("from_env")},
      {.name = "ambient-cube",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Valve's ambient cube (McTaggart 2004): six colours along +-x, +-y, +-z; 18 floats",
       .formula = t::ambient_cube::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {},
       .precompute = t::ambient_cube::precompute,
       .glsl = "irradiance/ambient_cube.glsl",
       .cpu = t::ambient_cube::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::ambient_cube::reference},
      {.name = "constant-ambient",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Constant ambient irradiance pi L_A; 3 floats",
       .formula = t::constant_ambient::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when from_env is false"),
                  P::flag("from_env", true, "L_A = the environment's mean radiance (precomputed)")},
       .precompute = t::constant_ambient::precompute,
       .glsl = "irradiance/constant_ambient.glsl",
       .cpu = t::constant_ambient::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::constant_ambient::reference,
       .environment = EnvironmentUse::whenFlag("from_env")},
      {.name = "ambient-reflectance",
       .family = "irradiance",
       .question = kAmbientReflectanceQuestion,
       .summary = "View-dependent ambient: R_A(v) L_A for Lambert, Phong, Blinn-Phong (table)",
       .formula = t::ambient_reflectance::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::integer("brdf", 2, 0, 2, "", "0 Lambert, 1 normalised Phong, 2 normalised Blinn-Phong"),
                  P::color("diffuse", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_d"),
                  P::color("specular", {0.5f, 0.5f, 0.5f}, 0, 1, "", "rho_s, the specular lobe's albedo at normal incidence"),
                  P::real("exponent", 32.0f, 0, 4096, "", "Phong / Blinn-Phong exponent s").sweepingMaterial({8.0f, 128.0f, 512.0f}),
                  P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)"),
                  P::color("ambient_radiance", {0.5f, 0.5f, 0.5f}, 0, 1e6, "W/(m^2 sr)", "L_A when ambient_from_env is false")},
       .precompute = t::ambient_reflectance::precompute,
       .glsl = "irradiance/ambient_reflectance.glsl",
       .cpu = t::ambient_reflectance::cpuTwin,
       .tolerance = kTableTolerance,
       .reference = t::ambient_reflectance::reference,
       .environment = EnvironmentUse::whenFlag("ambient_from_env")},
      {.name = "glossy-cube",
       .family = "glossy",
       .question = kGlossyQuestion,
       .summary = "Glossy reflection from a cube chain prefiltered with Phong or Gaussian lobes (brute-force reference)",
       .formula = t::glossy_cube::kFormula,
       .quantity = Quantity::Radiance,
       .params = concat({glossyLobeParams(), glossyChainParams("face side of level 0 (the mirror level)"),
                          {P::flag("seam_fix", true, "filter across cube faces (false: each face alone, seams)"),
                           P::choice("sampling", {"prefiltered", "box-mip"}, 0, "prefiltered lobe chain, or the plain box mip chain at the level of equal blur (blocky, seams: the seed's cube-map sampling artifacts)").sweeping({1})}}),
       .precompute = t::glossy_cube::precompute,
       .glsl = "glossy/glossy_cube.glsl",
       .cpu = t::glossy_cube::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::glossy_cube::reference},
      {.name = "glossy-map",
       .family = "glossy",
       .question = kGlossyQuestion,
       .summary = "Glossy reflection from a lat-long or dual paraboloid chain, prefiltered like glossy-cube's (to compare)",
       .formula = t::glossy_map::kFormula,
       .quantity = Quantity::Radiance,
       .params = concat({glossyLobeParams(),
                          {P::choice("map", {"equirect", "paraboloid"}, 0, "layout of the chain (level k: 2 n_k x n_k)").sweeping({1})},
                          glossyChainParams("n of level 0 (a power of two)")}),
       .precompute = t::glossy_map::precompute,
       .glsl = "glossy/glossy_map.glsl",
       .cpu = t::glossy_map::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::glossy_map::reference},
      {.name = "sh-basis",
       .family = "inspect",
       .summary = "One spherical harmonic Y_l^m (real, or the complex one's real or imaginary part) as a signed colour map",
       .formula = t::sh_basis::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::integer("l", 20, 0, 32, "", "degree l (bands 0..32)").sweeping({10, 32}),
                  P::integer("m", 10, -32, 32, "", "order m, -l..l (|m| > l: Y = 0); oscillations gather in theta as m -> l, in phi as m -> 0").sweeping({0, 15, 20, -15}),
                  P::choice("part", {"real", "complex-re", "complex-im"}, 0, "the real SH of src/sh/sh.h, or the real / imaginary part of the complex K P e^(i m phi)"),
                  P::flag("zonal", false, "show the zonal Y_l^0 = K_l P_l(cos theta) (m ignored)"),
                  P::real("scale", 0, 0, 100, "", "colour range: blue -scale .. white 0 .. red +scale; 0: max |Y| of this function")},
       .precompute = t::sh_basis::precompute,
       .glsl = "inspect/sh_basis.glsl",
       .cpu = t::sh_basis::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .value = t::sh_basis::valueTwin,
       .environment = EnvironmentUse::never()},
      {.name = "matcap",
       .family = "reflection",
       .question = kMirrorQuestion,
       .summary = "Matcap: a sphere map as a picture of a lit sphere, looked up by the view-space normal (Sloan 2001)",
       .formula = t::matcap::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::choice("matcap", {"clay_studio", "metal_shiny"}, 0, "the image in media/matcap (Blender's, CC0)"),
                  P::color("tint", {1, 1, 1}, 0, 1, "", "multiplies the matcap per channel")},
       .precompute = t::matcap::precompute,
       .glsl = "reflection/matcap.glsl",
       .cpu = t::matcap::cpuTwin,
       .tolerance = kTexturedTolerance,
       .environment = EnvironmentUse::never()},
      {.name = "irradiance-octahedral",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Octahedral irradiance map (n x n) of the environment, looked up by the normal (bilinear)",
       .formula = t::irradiance_octahedral::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::integer("size", 16, 2, 256, "texels", "map side n (n^2 texels)").sweeping({8, 32, 64}),
                  P::integer("method", 1, 0, 1, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order"),
                  P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order")},
       .precompute = t::irradiance_octahedral::precompute,
       .glsl = "irradiance/irradiance_octahedral.glsl",
       .cpu = t::irradiance_octahedral::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::irradiance_octahedral::reference},
      {.name = "zh3",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "ZH3 (Roughton et al., I3D 2024): L1 SH plus one quadratic zonal coefficient along the L1 axis; 15 floats (12 hallucinated)",
       .formula = t::zh3::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::choice("zonal", {"stored", "hallucinated"}, 0, "the zonal coefficient: projected and stored (3 floats), or hallucinated from L1 by the paper's curve fit (none)").sweeping({1}),
                  P::choice("axis", {"luminance", "per-channel"}, 0, "the zonal axis: the luminance-weighted L1 direction (one for all channels, no colour fringes), or each channel's own").sweeping({1})},
       .precompute = t::zh3::precompute,
       .glsl = "irradiance/zh3.glsl",
       .cpu = t::zh3::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::zh3::reference},
      {.name = "l1-nonlinear",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "L1 SH with Geomerics' non-linear reconstruction (Hazel & Doran, Enlighten; Hazel 2017): never negative; 12 floats",
       .formula = t::l1_nonlinear::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {},
       .precompute = t::l1_nonlinear::precompute,
       .glsl = "irradiance/l1_nonlinear.glsl",
       .cpu = t::l1_nonlinear::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::l1_nonlinear::reference},
      {.name = "ambient-dice",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Ambient Dice (Iwanicki & Sloan, EGSR 2017): a colour either side of the icosahedron's six vertex axes, fitted by least squares; 36 floats",
       .formula = t::ambient_dice::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {},
       .precompute = t::ambient_dice::precompute,
       .glsl = "irradiance/ambient_dice.glsl",
       .cpu = t::ambient_dice::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::ambient_dice::reference},
      {.name = "spherical-gaussians",
       .family = "irradiance",
       .question = kIrradianceQuestion,
       .summary = "Spherical Gaussians fitted to the radiance (Wang et al. 2009; Neubelt & Pettineo 2015), irradiance by Hill's SG x cosine fit; 27 floats at 9 lobes (3 a lobe)",
       .formula = t::spherical_gaussians::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::integer("lobes", 9, 4, 12, "", "N lobes on a Fibonacci lattice").sweeping({4, 6, 8, 10, 12}),
                  P::choice("solve", {"least-squares", "non-negative"}, 0, "amplitudes: least squares, or non-negative least squares (Lawson & Hanson: no lobe of negative light)").sweeping({1}),
                  P::real("sharpness", 0, 0, 100, "", "lambda of every lobe; 0: max(N / 5, 1.2) for least squares, 0.6 N for non-negative (each measured: the lowest error on the shipped maps)")},
       .precompute = t::spherical_gaussians::precompute,
       .glsl = "irradiance/spherical_gaussians.glsl",
       .cpu = t::spherical_gaussians::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::spherical_gaussians::reference},
      {.name = "ggx",
       .family = "lighting",
       .question = kBrdfLightsQuestion,
       .summary = "Lambert + GGX specular (height-correlated Smith, Schlick) under the scene's lights (each at its centre), plus ambient",
       .formula = t::ggx::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho"),
                  P::color("specular", {0.04f, 0.04f, 0.04f}, 0, 1, "", "F0, the specular reflectance at normal incidence (Schlick)"),
                  // Swept for the chart "BRDFs under area lights": the point-light error grows as the lobe sharpens.
                  P::real("roughness", 0.3f, 0.05, 1, "", "r, perceptual roughness (alpha = r^2; sharper when smaller)")
                      .sweepingMaterial({0.05f, 0.1f, 0.5f, 1.0f}),
                  P::color("ambient_reflectance", {0.5f, 0.5f, 0.5f}, 0, 1, "", "c_amb, the material's ambient colour"),
                  P::color("ambient_radiance", {0.03f, 0.03f, 0.03f}, 0, 1e6, "W/(m^2 sr)", "L_A, the constant ambient radiance")},
       .glsl = "lighting/ggx.glsl",
       .cpu = t::ggx::cpuTwin,
       .tolerance = kAnalyticTolerance,
       .reference = t::ggx::reference,
       .environment = EnvironmentUse::never()},
      {.name = "ggx-split-sum",
       .family = "glossy",
       .question = kSplitSumQuestion,
       .summary = "GGX environment light by the split sum (Karis 2013): a GGX chain and a DFG table, multiple scattering optional",
       .formula = t::ggx_split_sum::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::real("roughness", 0.4f, 0.02, 1, "", "perceptual roughness r (alpha = r^2); moves along the chain: lod = L r or L r (2 - r)")
                      .sweepingMaterial({0.1f, 0.7f}).shading(),
                  P::color("f0", {0.95f, 0.93f, 0.88f}, 0, 1, "", "Schlick's F0 per channel (silver)").shading(),
                  P::flag("multiscatter", true, "energy compensation for multiple scattering (Fdez-Aguera 2019), lit by the SH9 irradiance").shading(),
                  P::choice("prefilter", {"importance", "exact"}, 0, "GGX importance sampling with filtered importance sampling (Krivanek & Colbert 2008, as cmgen), or the exact convolution over every texel of the base cube").sweeping({1}),
                  P::integer("samples", 64, 1, 4096, "", "importance sampling: samples per texel").sweeping({16, 256}),
                  P::choice("mip_mapping", {"linear", "quadratic"}, 1, "roughness to mip level: linear L r (glTF-IBL-Sampler) or quadratic L r (2 - r) (filament)").sweeping({0}).shading(),
                  P::integer("size", 128, 8, 1024, "texels", "face side of level 0 (the mirror)").sweeping({64, 256}),
                  P::integer("levels", 6, 2, 11, "", "levels of the chain, at most log2(size) + 1; level k holds roughness lod^-1(k)"),
                  P::choice("dfg", {"table", "karis"}, 0, "the lab's DFG table, or Karis's analytic fit (2014, mobile)").sweeping({1}).shading(),
                  P::integer("dfg_size", 32, 16, 128, "texels", "side of the DFG table (three.js 32, filament 128)").sweeping({16, 128}),
                  P::choice("dfg_depth", {"8-bit", "half", "float"}, 1, "storage of the DFG table (glTF-IBL-Sampler 8-bit, filament and three.js half)").sweeping({0, 2})},
       .precompute = t::ggx_split_sum::precompute,
       .glsl = "glossy/ggx_split_sum.glsl",
       .cpu = t::ggx_split_sum::cpuTwin,
       .tolerance = kTexturedTolerance,  // a trilinear lookup in the chain, a bilinear one in the DFG table
       .reference = t::ggx_split_sum::reference},
      {.name = "dfg-table",
       .family = "inspect",
       .summary = "The split sum's DFG table (A, B) at the pixel's n.v and a roughness, its sum, or its error from size and bit depth",
       .formula = t::dfg_table::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::real("roughness", 0.5f, 0, 1, "", "perceptual roughness of the table's row shown").shading(),
                  P::integer("size", 32, 16, 128, "texels", "side of the table").sweeping({16, 128}),
                  P::choice("depth", {"8-bit", "half", "float"}, 0, "storage of the table"),
                  P::choice("show", {"A and B", "albedo", "error"}, 0, "red A, green B | E_ss = A + B | table - exact, blue < 0 < red over +-error_scale").shading(),
                  P::real("error_scale", 0.004f, 1e-5, 1, "", "show = error: the colour range (1/255 = 0.0039, an 8-bit step)").shading()},
       .precompute = t::dfg_table::precompute,
       .glsl = "inspect/dfg_table.glsl",
       .cpu = t::dfg_table::cpuTwin,
       .tolerance = kTableTolerance,  // bilinear lookups in smooth tables
       .environment = EnvironmentUse::never()},
      {.name = "ltc",
       .family = "lighting",
       .question = kAreaSpecularQuestion,
       .summary = "Linearly transformed cosines: GGX specular and Lambert diffuse from rect, polygon and disc lights (the lab's fitted tables)",
       .formula = t::ltc::kFormula,
       .quantity = Quantity::Radiance,
       .params = ltcParams(),
       .precompute = t::ltc::precompute,
       .glsl = "lighting/ltc.glsl",
       .cpu = t::ltc::cpuTwin,
       .tolerance = kTexturedTolerance,
       .reference = t::ltc::reference,
       .environment = EnvironmentUse::never(),
       .lights = LightUse::only({LightKind::Rect, LightKind::Polygon, LightKind::Disc})},
      {.name = "representative-point",
       .family = "lighting",
       .question = kAreaSpecularQuestion,
       .summary = "GGX from sphere lights: Karis's representative point (widened, renormalised) or the point light; diffuse exact",
       .formula = t::representative_point::kFormula,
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
       .cpu = t::representative_point::cpuTwin,
       .tolerance = kTerminatorTolerance,
       .reference = t::representative_point::reference,
       .environment = EnvironmentUse::never(),
       .lights = LightUse::only({LightKind::Sphere})},
      {.name = "polygon-light-exact",
       .family = "lighting",
       .question = kSphereLightsQuestion,
       .summary = "Rect and polygon lights, exact: Lambert's edge formula over the polygon clipped to the horizon (Arvo 1995)",
       .formula = t::polygon_light_exact::kFormula,
       .quantity = Quantity::Irradiance,
       .params = {P::choice("clip", {"exact", "none"}, 0,
                            "the polygon clipped to the horizon (exact), or whole: its part below the horizon subtracts "
                            "(too dark where a light straddles the horizon, clamped at 0)")
                      .sweeping({1})},
       .glsl = "lighting/polygon_light_exact.glsl",
       .cpu = t::polygon_light_exact::cpuTwin,
       .tolerance = kPolygonSliverTolerance,
       .reference = t::polygon_light_exact::reference,
       .environment = EnvironmentUse::never(),
       .lights = LightUse::only({LightKind::Rect, LightKind::Polygon})},
      {.name = "ltc-lobe",
       .family = "inspect",
       .summary = "The lobe LTC fits over the hemisphere of directions (the sphere's normals, n = +Z): GGX's, the lab's fitted LTC, the clamped cosine it transforms, or their difference",
       .formula = t::ltc_lobe::kFormula,
       .quantity = Quantity::Radiance,
       .params = {P::real("roughness", 0.5f, 0.05, 1, "", "r, GGX's perceptual roughness (alpha = r^2)"),
                  P::real("view_angle", 60.0f, 0, 89, "deg", "theta_v, the view's angle from n (the viewer towards +X)"),
                  P::choice("show", {"ggx", "ltc", "cosine", "difference"}, 1,
                            "GGX's f_s cos (F = 1) | the fitted A D(w) | the clamped cosine D_o before the transform | "
                            "LTC - GGX, blue < 0 < red").shading(),
                  P::real("range", 1.0f, 0.01, 100, "", "the colour map's top, in GGX lobe peaks (the cosine: in its own peak 1/pi)").shading(),
                  P::real("error_scale", 0.1f, 1e-4, 1, "", "show = difference: the colour range, +- this many GGX lobe peaks").shading(),
                  P::choice("table_size", {"32", "64"}, 1, "the fitted table's side (media/ltc/ggx-<n>)"),
                  P::choice("precision", {"float", "half"}, 0, "the table as stored: 32-bit or half floats")},
       .precompute = t::ltc_lobe::precompute,
       .glsl = "inspect/ltc_lobe.glsl",
       .cpu = t::ltc_lobe::cpuTwin,
       .tolerance = kLobeTolerance,
       .environment = EnvironmentUse::never()},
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

TechniqueCatalog registryCatalog() {
  TechniqueCatalog c;
  c.specs = [](const std::string& n) -> const std::vector<ParamSpec>* {
    for (const Technique& t : techniques())
      if (t.name == n) return &t.params;
    return nullptr;
  };
  for (const Technique& t : techniques()) c.names.push_back(t.name);
  return c;
}

}  // namespace shadelab
