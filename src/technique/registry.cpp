#include "technique/registry.h"

#include "technique/rows.h"

#include "core/error.h"

namespace shadelab {

// The techniques, one line each, in the table's order (list, the docs, the panel). A technique
// is glsl/<family>/<name>.glsl beside src/<family>/<name>.cpp, which holds its C++ twin and
// defines its row (twin::<name>::row(): name, summary, parameters, precompute, shader, twin,
// tolerance, reference, question); what rows share is in technique/rows.h.
#define SHADELAB_TECHNIQUES(X) \
  X(equirect_mirror) \
  X(lambert_directional) \
  X(cube_mirror) \
  X(isocube_mirror) \
  X(paraboloid_mirror) \
  X(octahedral_mirror) \
  X(octahedral_ea_mirror) \
  X(sinusoidal_mirror) \
  X(spheremap_mirror) \
  X(texel_density) \
  X(lambert) \
  X(phong) \
  X(blinn_phong) \
  X(light_vector) \
  X(wrap_lighting) \
  X(sphere_light_seed) \
  X(sphere_light_exact) \
  X(irradiance_map) \
  X(irradiance_cube) \
  X(sh_irradiance) \
  X(hemisphere_exact) \
  X(hemisphere_sine) \
  X(ambient_cube) \
  X(constant_ambient) \
  X(ambient_reflectance) \
  X(glossy_cube) \
  X(glossy_map) \
  X(sh_basis) \
  X(matcap) \
  X(irradiance_octahedral) \
  X(zh3) \
  X(l1_nonlinear) \
  X(ambient_dice) \
  X(spherical_gaussians) \
  X(ggx) \
  X(ggx_split_sum) \
  X(dfg_table) \
  X(ltc) \
  X(representative_point) \
  X(polygon_light_exact) \
  X(ltc_lobe)

namespace twin {
#define SHADELAB_TECHNIQUE_DECLARE(ns) \
  namespace ns {                      \
  Technique row();                    \
  }
SHADELAB_TECHNIQUES(SHADELAB_TECHNIQUE_DECLARE)
#undef SHADELAB_TECHNIQUE_DECLARE

// Named GPU-vs-CPU tolerances (see tests/test_pixel_diff.cpp, which also proves each one
// catches a shader that is 1% off, and a realistic slip).
constexpr Tolerance kTexturedTolerance{1e-3f, 1e-3f,
    "texture filtering: llvmpipe's LOD and bilinear weights are fixed-point (measured 1.6e-4 on city)",
    5e-4f};  // p99 relative over the object: measured up to 6e-5 (sinusoidal-mirror, city, 160x90)

// Reflectance and footprint filtering, for every mirror (reflection/mirror_common.h: MirrorFilter). The
// filter sweep shows, at the default size, how much of the error is the filter's.
// Shading-only: a mirror's precompute is its map (mirror_common.h, precomputeMap), made from the
// size alone, so the filter's sweep and a reflectance slider share it.
std::vector<ParamSpec> mirrorFilterParams() {
  return {P::color("reflectance", {1, 1, 1}, 0, 1, "", "mirror reflectance F0 per channel").shading(),
          P::choice("filter", {"none", "trilinear", "anisotropic", "supersample"}, 1,
                    "over the pixel's footprint: none (level 0, aliasing), trilinear (isotropic mip LOD from the "
                    "footprint), anisotropic (taps lookups along its major axis, GL's rule), supersample (taps x taps rays)")
              .sweeping({0, 2, 3})
              .shading(),
          P::integer("taps", 4, 1, 16, "", "anisotropic: lookups along the major axis; supersample: rays per side").shading()};
}

// Explicit anisotropic taps (reflection/mirror_common.h) along the footprint's major axis: where the
// two axes are nearly equal the GPU's derivatives and the twin's ray differentials pick the axis
// differently, and a few pixels differ by up to 16% (measured 4 to 5 of 3852 object pixels over
// 2%, 160x90, on city and studio: octahedral-ea, isocube and sphere-map mirrors).
const BranchTolerance kAnisotropicMirrorTolerance{"filter", "anisotropic", {1e-3f, 3e-3f,
    "anisotropic taps: the major axis picked differently where the axes are nearly equal (measured 1.3e-3 of the pixels over 2%)",
    5e-4f}};

// Parameters every map mirror has.
std::vector<ParamSpec> mirrorParams(int size, std::vector<ParamSpec> extra) {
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

// The BRDF rows' material: albedo, specular lobe, ambient (RTR 4th ed. §10.6).
std::vector<ParamSpec> brdfParams(bool specular, float exponent) {
  std::vector<ParamSpec> p{P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho")};
  if (specular) {
    p.push_back(P::color("specular", {0.3f, 0.3f, 0.3f}, 0, 1, "", "rho_s, the specular lobe's reflectance at normal incidence"));
    // Swept for the chart "BRDFs under area lights": the point-light error grows with the lobe's sharpness.
    p.push_back(P::real("exponent", exponent, 1, 10000, "", "s, the lobe's exponent (sharper when larger)")
                    .sweepingMaterial({8.0f, 32.0f, 128.0f, 512.0f}));
  }
  for (ParamSpec& a : ambientParams()) p.push_back(std::move(a));
  return p;
}

// The lit rows' constant ambient, c_amb L_A (RTR 4th ed. §10.6 as brdfParams).
std::vector<ParamSpec> ambientParams() {
  return {P::color("ambient_reflectance", {0.5f, 0.5f, 0.5f}, 0, 1, "", "c_amb, the material's ambient colour"),
          P::color("ambient_radiance", {0.03f, 0.03f, 0.03f}, 0, 1e6, "W/(m^2 sr)", "L_A, the constant ambient radiance")};
}

// The GGX area-light rows' material (Karis 2013, "Real Shading in Unreal Engine 4": alpha = r^2).
std::vector<ParamSpec> ggxAreaMaterialParams() {
  return {P::color("albedo", {0.5f, 0.5f, 0.5f}, 0, 1, "", "diffuse reflectance rho (Lambert)"),
          P::color("f0", {0.04f, 0.04f, 0.04f}, 0, 1, "", "F0, the specular reflectance at normal incidence (Schlick)"),
          P::real("roughness", 0.3f, 0, 1, "", "r, GGX's perceptual roughness (alpha = r^2)").sweepingMaterial({0.05f, 0.15f, 0.5f, 1.0f})};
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
          P::integer("levels", 7, 2, 11, "", "seed chain: levels in the chain, at most log2(size) + 1 (when not given: 7, or as many as size holds)"),
          P::real("top_exponent", 1, 0.01, 1e4, "", "seed chain: exponent of the last level; level k has e_top 4^(levels-1-k)")};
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

const DomainCase kInsideSeenAtCentre{
    "inside-light",
    "the shading point is inside a sphere or tube light, which is then on every side (E = pi L over the hemisphere), "
    "but the method sees it at its centre (pi L times the cosine towards the centre): the method's value, marked",
    false};
const DomainCase kAtPointLight{
    "at-point-light", "a point light at the shading point: 1/d^2 is unbounded and it has no direction; the lab returns 0, marked",
    false};
const DomainCase kInLightPlane{
    "in-light-plane",
    "the shading point lies in the plane of a rect, polygon or disc light, which it sees edge-on (no solid angle): "
    "the lab returns 0, the limit",
    true};

const DomainCase* centreDomain(const ParamValues&, const Light& L, const Surface& s) {
  switch (lightPlace(L, s.position)) {
    case LightPlace::Inside: return &kInsideSeenAtCentre;
    case LightPlace::AtPoint: return &kAtPointLight;
    case LightPlace::InPlane: return &kInLightPlane;
    case LightPlace::Apart: break;
  }
  return nullptr;
}

}  // namespace twin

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
#define SHADELAB_TECHNIQUE_ROW(ns) twin::ns::row(),
      SHADELAB_TECHNIQUES(SHADELAB_TECHNIQUE_ROW)
#undef SHADELAB_TECHNIQUE_ROW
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
  c.unread = [](const std::string& n, const ParamValues& v) { return findTechnique(n).unreadGiven(v); };
  for (const Technique& t : techniques()) c.names.push_back(t.name);
  return c;
}

}  // namespace shadelab
