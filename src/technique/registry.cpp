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
SHADELAB_TECHNIQUE(glossy_cube)
SHADELAB_TECHNIQUE(glossy_map)
#undef SHADELAB_TECHNIQUE

namespace {
using P = ParamSpec;
namespace t = twin;

// Named GPU-vs-CPU tolerances (see tests/test_pixel_diff.cpp, which also proves each one
// catches a shader that is 3% off).
constexpr Tolerance kTexturedTolerance{1e-3f, 1e-3f,
    "texture filtering: llvmpipe's LOD and bilinear weights are fixed-point (measured 1.6e-4 on city)"};
// The map mirrors' reference: the same reflection looked up in the source map itself.
const CpuTwin kSourceLookup = twin::equirect_mirror::cpuTwin;

// Parameters every map mirror has.
std::vector<ParamSpec> mirrorParams(int size, std::vector<ParamSpec> extra = {}) {
  std::vector<ParamSpec> p = {P::color("reflectance", {1, 1, 1}, 0, 1, "", "mirror reflectance F0 per channel"),
                              P::flag("filtered", true, "mip LOD from the reflected footprint (false: level 0, aliasing)"),
                              P::integer("size", size, 4, 2048, "texels", "map resolution: face side, or the map's height")};
  p.insert(p.end(), extra.begin(), extra.end());
  return p;
}
constexpr Tolerance kAnalyticTolerance{5e-4f, 1e-3f,
    "float maths only: ulp-level differences, a pixel of silhouette (measured 7e-5 on city)"};

}  // namespace

const std::vector<Technique>& techniques() {
  static const std::vector<Technique> table = {
      // name, family, summary, formula, quantity, parameters, precompute, shader, CPU twin, tolerance
      {"equirect-mirror", "reflection", "Mirror reflection looked up in the equirectangular environment", t::equirect_mirror::kFormula, Quantity::Radiance, {P::color("reflectance", {1, 1, 1}, 0, 1, "", "mirror reflectance F0 per channel"), P::flag("filtered", true, "mip-mapped lookup with LOD from ray differentials (false: level 0, aliasing)")}, nullptr, "reflection/equirect_mirror.glsl", t::equirect_mirror::cpuTwin, kTexturedTolerance},
      {"lambert-directional", "lighting", "One directional light on a Lambert surface, plus constant ambient", t::lambert_directional::kFormula, Quantity::Radiance, {P::color("albedo", {0.6f, 0.6f, 0.6f}, 0, 1, "", "diffuse reflectance rho"), P::direction("light_direction", {0.5f, 1.0f, 0.6f}, "towards the light (normalised)"), P::color("light_irradiance", {2.5f, 2.4f, 2.2f}, 0, 1e6, "W/m^2", "E_L, irradiance on a surface facing the light"), P::color("ambient_reflectance", {0.6f, 0.6f, 0.6f}, 0, 1, "", "c_amb, the material's ambient colour (Lambert: R_A = albedo)"), P::color("ambient_radiance", {0.1f, 0.1f, 0.1f}, 0, 1e6, "W/(m^2 sr)", "L_A, used when ambient_from_env is false"), P::flag("ambient_from_env", true, "L_A = the environment's mean radiance (precomputed)")}, t::lambert_directional::precompute, "lighting/lambert_directional.glsl", t::lambert_directional::cpuTwin, kAnalyticTolerance},
      {"cube-mirror", "reflection", "Mirror reflection from a cube map (GL cube texture, seamless)", t::cube_mirror::kFormula, Quantity::Radiance, mirrorParams(256), t::cube_mirror::precompute, "reflection/cube_mirror.glsl", t::cube_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"isocube-mirror", "reflection", "Mirror reflection from an equal-area isocube, through the cube hardware", t::isocube_mirror::kFormula, Quantity::Radiance, mirrorParams(256), t::isocube_mirror::precompute, "reflection/isocube_mirror.glsl", t::isocube_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"paraboloid-mirror", "reflection", "Mirror reflection from a dual paraboloid map", t::paraboloid_mirror::kFormula, Quantity::Radiance, mirrorParams(256), t::paraboloid_mirror::precompute, "reflection/paraboloid_mirror.glsl", t::paraboloid_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"octahedral-mirror", "reflection", "Mirror reflection from an octahedral map", t::octahedral_mirror::kFormula, Quantity::Radiance, mirrorParams(512), t::octahedral_mirror::precompute, "reflection/octahedral_mirror.glsl", t::octahedral_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"octahedral-ea-mirror", "reflection", "Mirror reflection from an equal-area octahedral map", t::octahedral_ea_mirror::kFormula, Quantity::Radiance, mirrorParams(512), t::octahedral_ea_mirror::precompute, "reflection/octahedral_ea_mirror.glsl", t::octahedral_ea_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"sinusoidal-mirror", "reflection", "Mirror reflection from a sinusoidal equal-area map", t::sinusoidal_mirror::kFormula, Quantity::Radiance, mirrorParams(512), t::sinusoidal_mirror::precompute, "reflection/sinusoidal_mirror.glsl", t::sinusoidal_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"spheremap-mirror", "reflection", "Mirror reflection from a sphere map made for one view (view dependent)", t::spheremap_mirror::kFormula, Quantity::Radiance, mirrorParams(512, {P::direction("view", {0, 0, -1}, "the view the sphere map is made for (its camera's direction)")}), t::spheremap_mirror::precompute, "reflection/spheremap_mirror.glsl", t::spheremap_mirror::cpuTwin, kTexturedTolerance, kSourceLookup},
      {"texel-density", "maps", "Where a map spends its texels: solid angle per texel on the sphere, as a heatmap", t::texel_density::kFormula, Quantity::Radiance, {P::choice("map", {"equirect", "sinusoidal", "spheremap", "cube", "isocube", "paraboloid", "octahedral", "octahedral-ea"}, 3, "the map whose texel density is shown (blue: large texels, red: small)")}, nullptr, "maps/texel_density.glsl", t::texel_density::cpuTwin, kAnalyticTolerance},
      {"glossy-cube", "glossy", "Glossy reflection from a cube chain prefiltered with Phong or Gaussian lobes (brute-force reference)", t::glossy_cube::kFormula, Quantity::Radiance, {P::color("reflectance", {1, 1, 1}, 0, 1, "", "specular reflectance F0 per channel"), P::real("exponent", 64, 1, 1e5, "", "lobe exponent e (Phong cos^e; Gauss sigma = 1/sqrt(e) rad); mip = 1 + 0.5 log2(e_1 / e)"), P::choice("lobe", {"gauss", "phong"}, 1, "lobe of the chain and the reference"), P::integer("size", 128, 8, 1024, "texels", "face side of level 0 (the mirror level)"), P::integer("levels", 7, 2, 11, "", "levels in the chain, at most log2(size) + 1"), P::real("top_exponent", 1, 0.01, 1e4, "", "exponent of the last level; level k has e_top 4^(levels-1-k)"), P::flag("seam_fix", true, "filter across cube faces (false: each face alone, seams)"), P::choice("sampling", {"prefiltered", "box-mip"}, 0, "prefiltered lobe chain, or the plain box mip chain at the level of equal blur (blocky, seams: the seed's cube-map sampling artifacts)")}, t::glossy_cube::precompute, "glossy/glossy_cube.glsl", t::glossy_cube::cpuTwin, kTexturedTolerance, t::glossy_cube::reference},
      {"glossy-map", "glossy", "Glossy reflection from a lat-long or dual paraboloid chain, prefiltered like glossy-cube's (to compare)", t::glossy_map::kFormula, Quantity::Radiance, {P::color("reflectance", {1, 1, 1}, 0, 1, "", "specular reflectance F0 per channel"), P::real("exponent", 64, 1, 1e5, "", "lobe exponent e (Phong cos^e; Gauss sigma = 1/sqrt(e) rad); mip = 1 + 0.5 log2(e_1 / e)"), P::choice("lobe", {"gauss", "phong"}, 1, "lobe of the chain and the reference"), P::choice("map", {"equirect", "paraboloid"}, 0, "layout of the chain (level k: 2 n_k x n_k)"), P::integer("size", 128, 8, 1024, "texels", "n of level 0 (a power of two)"), P::integer("levels", 7, 2, 11, "", "levels in the chain, at most log2(size) + 1"), P::real("top_exponent", 1, 0.01, 1e4, "", "exponent of the last level; level k has e_top 4^(levels-1-k)")}, t::glossy_map::precompute, "glossy/glossy_map.glsl", t::glossy_map::cpuTwin, kTexturedTolerance, t::glossy_map::reference},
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
