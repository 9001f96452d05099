// What the mirror techniques share (not a technique): the reflected direction with its pixel
// footprint, the footprint LOD, building a map from the environment, the lookup in it and the
// twin; a map mirror's own file holds only its map (where a direction lands, the texel solid
// angle there).
// GLSL twin: glsl/reflection/mirror_common.glsl.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "technique/technique.h"

namespace shadelab::twin {

// How a map mirror filters its lookups over the pixel's footprint (the `filter` and `taps`
// parameters; GLSL: FILTER_* of technique/choices.glsl).
//   none:        one lookup at level 0 (aliasing);
//   trilinear:   one lookup, isotropic mip LOD from the footprint's solid angle (as GL would
//                with an isotropic footprint);
//   anisotropic: `taps` lookups spread along the footprint's major axis, each with the LOD of a
//                square of side max(major / taps, minor) (GL's EXT_texture_filter_anisotropic
//                rule, taken explicitly through textureLod so the CPU twin follows it exactly);
//   supersample: taps x taps reflected rays over the pixel (footprintDirection), each trilinear
//                over its share of the footprint.
enum class MirrorFilter { None, Trilinear, Anisotropic, Supersample };
struct MirrorFiltering {
  MirrorFilter filter = MirrorFilter::Trilinear;
  int taps = 4;
};
MirrorFiltering mirrorFiltering(const ParamValues& p);  // reads `filter` (by its options' names) and `taps`

// The reflected direction at (a, b) in [-1/2, 1/2]^2 of the pixel: view and normal moved by
// the ray differentials (Igehy 1999), then reflected. (0, 0) is the pixel's own reflection.
glm::vec3 footprintDirection(const Surface& s, float a, float b);

// The mirror reflection filtered over the pixel's footprint: lookup(r, dx, dy) returns the map's
// radiance towards world direction r for a footprint spanned by the direction changes dx, dy
// (zero: level 0). Twin of filteredMirror() in glsl/reflection/mirror_common.glsl.
template <class Lookup>
glm::vec3 filteredMirror(const Surface& s, MirrorFiltering f, Lookup&& lookup) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  if (f.filter == MirrorFilter::None) return lookup(r, glm::vec3(0.0f), glm::vec3(0.0f));
  const glm::vec3 dx = glm::reflect(-(s.view + s.dVdx), glm::normalize(s.normal + s.dNdx)) - r;
  const glm::vec3 dy = glm::reflect(-(s.view + s.dVdy), glm::normalize(s.normal + s.dNdy)) - r;
  const float pMax = std::max(glm::length(dx), glm::length(dy));
  if (f.filter == MirrorFilter::Trilinear || !(pMax > 1e-20f)) return lookup(r, dx, dy);
  const float k = float(f.taps);
  glm::vec3 sum(0.0f);
  if (f.filter == MirrorFilter::Anisotropic) {
    const glm::vec3 major = glm::length(dx) >= glm::length(dy) ? dx : dy;
    const float pMin = glm::length(glm::cross(dx, dy)) / pMax;
    const float side = std::max(pMax / k, pMin);
    const glm::vec3 u = major / pMax, w = glm::normalize(glm::cross(r, u));
    for (int i = 0; i < f.taps; ++i) {
      const float t = (float(i) + 0.5f) / k - 0.5f;
      sum += lookup(glm::normalize(r + t * major), u * side, w * side);
    }
    return sum / k;
  }
  for (int j = 0; j < f.taps; ++j)
    for (int i = 0; i < f.taps; ++i)
      sum += lookup(footprintDirection(s, (float(i) + 0.5f) / k - 0.5f, (float(j) + 0.5f) / k - 0.5f), dx / k, dy / k);
  return sum / (k * k);
}

// LOD that matches the footprint to the texel solid angle where r lands (isotropic):
// 0.5 log2(footprint / texel), clamped to the chain.
float footprintLod(float footprint, float texelSolidAngle, float maxLevel);

// The environment resampled into `map` (size n: the layout is aspectW n x aspectH n), mipmapped,
// as Precomputed::textures[uniform] (or cubes[uniform] for cube layouts), with
// floats["u_mapMaxLevel"].
// frame: map-frame directions -> environment-map directions (identity but for the sphere map).
Precomputed precomputeMap(const Environment& env, const std::string& map, int n, const std::string& uniform,
                          const glm::mat3& frame = glm::mat3(1.0f));

// The reference for every mirror technique: the pixel's true mean, a box filter over its
// footprint (footprintDirection over the pixel) of the full-resolution source, bilinear at
// level 0. The source is split into its brightest texels (at most 1024, each over 16 x the mean
// luminance: the sun) and the rest, clamped at their threshold. The rest takes 16 x 16 stratified
// rays; the bright part is sampled 128 x 128 times over the pixel, only in the 1/16 x 1/16
// cells whose directions can reach a bright texel's support, so a sun of a few texels inside
// a footprint is resolved. referenceQuality q multiplies both sample counts by about q.
CpuShader mirrorReference(const ShadeInputs& in);

// A map mirror's lookup: the map's radiance at `where` (a uv in a 2D layout, or the direction
// the cube hardware reads), its LOD from the footprint dx, dy against the texel solid angle
// there (footprintLod). Twins of mapMirror() in glsl/reflection/mirror_common.glsl.
glm::vec3 mapMirror(const Texture2D& map, glm::vec2 where, float texelSolidAngle, glm::vec3 dx, glm::vec3 dy);
glm::vec3 mapMirror(const CubeTexture& map, glm::vec3 where, float texelSolidAngle, glm::vec3 dx, glm::vec3 dy);

// A map mirror's function: the reflection towards world direction r, footprint dx, dy, looked up
// in `map` of size n; toMap takes world directions into the map's frame.
template <class Map>
using MapMirrorFn = glm::vec3 (*)(const Map& map, const glm::mat3& toMap, glm::vec3 r, glm::vec3 dx, glm::vec3 dy, int n);
// A map mirror's CPU twin: reads reflectance, filter, taps, size, u_map (and the precomputed
// view frame, if any) once per render, then shades every pixel with `mirror` as the lookup.
CpuShader mapMirrorTwin(const ShadeInputs& in, MapMirrorFn<Texture2D> mirror);
CpuShader mapMirrorTwin(const ShadeInputs& in, MapMirrorFn<CubeTexture> mirror);

// A map mirror's registry row: all but its own map (name, summary, formula, shader, default size,
// precompute and twin; extra parameters after size) is what every map mirror shares: the
// question, the filter and size parameters, the tolerances and mirrorReference.
struct MapMirrorRow {
  const char* name;
  const char* summary;
  const char* formula;
  const char* glsl;
  int size;
  PrecomputeFn precompute;
  CpuTwin cpu;
  std::vector<ParamSpec> extra = {};
};
Technique mapMirrorRow(const MapMirrorRow& m);

// An orthonormal frame whose +z points back along `view` (the sphere map's camera looks along
// view): columns x, y, z in world coordinates; world -> map frame is its transpose.
glm::mat3 viewFrame(glm::vec3 view);

}  // namespace shadelab::twin
