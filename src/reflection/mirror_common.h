// What the map mirror techniques share (not a technique): the reflected direction with its
// pixel footprint, the footprint LOD, and building a map from the environment.
// GLSL twin: glsl/reflection/mirror_common.glsl.
#pragma once
#include <string>

#include "technique/technique.h"

namespace shadelab::twin {

struct Reflection {
  glm::vec3 r;      // r = 2(n.v)n - v
  float footprint;  // solid angle the pixel's reflected rays cover, |dR/dx x dR/dy| (sr)
};
// Reflection with ray differentials (Igehy 1999); filtered = false gives a zero footprint.
Reflection mirrorReflection(const Surface& s, bool filtered);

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
// footprint: 8 x 8 reflected rays spread with the ray differentials, each looked up in the
// full-resolution source at level 0 (no mip filtering to approximate).
CpuShader mirrorReference(const ShadeInputs& in);

// A map stored as one 2D texture: where a direction (in the map's frame) lands, and the texel
// solid angle there at n texels per unit of the layout.
struct AtlasMap {
  glm::vec2 (*dirToUv)(glm::vec3 d);
  float (*texelSolidAngleAt)(glm::vec3 d, float n);
};
// The reflection looked up in such a map; toMap takes world directions into the map's frame.
glm::vec3 atlasMirror(const Texture2D& map, const AtlasMap& m, const glm::mat3& toMap, const Surface& s, bool filtered,
                      int n);
// A map mirror's CPU twin: reads reflectance, filtered, size, u_map (and the precomputed view
// frame, if any) once per render, then shades every pixel with `mirror`.
using AtlasMirrorFn = glm::vec3 (*)(const Texture2D& map, const glm::mat3& toMap, const Surface& s, bool filtered, int n);
CpuShader atlasMirrorTwin(const ShadeInputs& in, AtlasMirrorFn mirror);

// An orthonormal frame whose +z points back along `view` (the sphere map's camera looks along
// view): columns x, y, z in world coordinates; world -> map frame is its transpose.
glm::mat3 viewFrame(glm::vec3 view);

}  // namespace shadelab::twin
