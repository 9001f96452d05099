// Every environment parameterisation the lab knows, behind one table: an image layout (aspect),
// direction <-> atlas uv, the texel solid angle (analytic where the map has a closed form, else
// Gauss quadrature of the Jacobian), and area-weighted resampling between any two of them.
#pragma once
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include <optional>

#include "core/image.h"
#include "core/texture.h"
#include "mapping/cubemap.h"

namespace shadelab::mapping {

struct MapSpec {
  std::string name;
  const char* summary;
  const char* citation;
  int aspectW, aspectH;  // width : height of the layout (a size n gives aspectW*n x aspectH*n)
  bool output;           // convert can write it (all can be read)
  glm::vec2 (*dirToUv)(glm::vec3 dir);
  bool (*uvToDir)(glm::vec2 uv, glm::vec3& dir);  // false outside the valid area (dir still set)
  double (*texelSolidAngle)(int i, int j, int w, int h);  // null: numerical quadrature
  Wrap wrapS, wrapT;
  const char* weakness;  // where the seed says it is weak: singularities, seams
  // Every part of the valid area of uv subtends the same solid angle (a constant Jacobian), so
  // resample weighs its samples equally rather than by a numerical Jacobian.
  bool equalArea = false;
};

const std::vector<MapSpec>& allMaps();
const MapSpec& findMap(const std::string& name);  // throws Error listing the known maps

// Throws Error "file: ..." when w x h does not fit the layout's aspect.
void checkSize(const MapSpec& m, int w, int h, const std::string& file);

// Texel solid angle: the map's formula, or 8x8 Gauss-Legendre quadrature of |du_dir x dv_dir|
// over the texel's valid part.
double texelSolidAngle(const MapSpec& m, int i, int j, int w, int h);
double numericTexelSolidAngle(const MapSpec& m, int i, int j, int w, int h);

struct Uniformity {
  double minSolidAngle, maxSolidAngle, ratio;  // over texels wholly inside the valid area
  double usedFraction;                         // texels with any valid area
  double totalSolidAngle;                      // 4 pi for a complete map
};
Uniformity uniformity(const MapSpec& m, int w, int h);

// A map image in memory, sampled by direction with bilinear filtering (level 0). Cube layouts
// (cube, cube-cross, isocube) are sampled as a seamless cube texture, not as an atlas.
struct MapImage {
  const MapSpec* map = nullptr;
  Texture2D tex;
  std::optional<CubeTexture> cube;
  bool isocubeWarp = false;
  const Texture2D* view = nullptr;  // viewMapImage(): a texture owned elsewhere, read in place of tex
  const Texture2D& texture() const { return view ? *view : tex; }
  glm::vec3 lookup(glm::vec3 dir) const;
};
// The six faces (6n x n face list) of a cube or isocube layout, or of a cross.
Image cubeFaceList(const MapSpec& m, const Image& img);
MapImage makeMapImage(const MapSpec& m, Image img, const std::string& name);
// The same for a 2D layout without a copy: reads tex's level 0 (with the map's wrap modes), which
// must outlive the result. (A precompute from the environment copied its 6 MB map before.)
MapImage viewMapImage(const MapSpec& m, const Texture2D& tex, const std::string& name);

// Resamples src into map `to` of w x h texels: each target texel is the solid-angle-weighted
// mean of k x k samples spread over it (k from the texel size ratio), keeping HDR values. Texels
// outside the target's valid area get the radiance of the nearest valid direction.
// frame rotates target-map directions into the source's frame (a sphere map made for a view).
Image resample(const MapImage& src, const MapSpec& to, int w, int h, const glm::mat3& frame = glm::mat3(1.0f));

}  // namespace shadelab::mapping
