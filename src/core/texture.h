// A CPU texture that samples the way GL does (OpenGL 4.6 core spec §8.14, "Texture
// Minification"; the same rules in GL 3.3 and GLES 3.0): texel centres at (i + 0.5) / size,
// bilinear weights, REPEAT or CLAMP_TO_EDGE wrap, and LINEAR_MIPMAP_LINEAR between the two
// levels around an explicit LOD. The GL path uploads exactly these levels, so both paths
// filter the same data.
#pragma once
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/image.h"

namespace shadelab {

enum class Wrap { Repeat, ClampToEdge };
// How the GL path stores the texels: RGBA32F, or RGB9_E5 (4 bytes; the texels must already be
// quantised by core/rgb9e5.h, so that both paths hold the same values).
enum class TexelFormat { Rgba32f, Rgb9e5 };

// The two neighbouring texel indices along one axis and the weight of the second (GL_LINEAR),
// wrapped. After the coordinate is reduced to [0, 1) for REPEAT, i0 is in [-1, n-1], so a compare
// replaces the modulo. Inline: resample's lookups (mapping/maps.cpp) are most of its time.
inline void axisTexels(float u, int n, Wrap w, int& i0, int& i1, float& frac) {
  // Last line of defence (inputs are validated where they enter): a NaN or infinite coordinate
  // samples texel 0 instead of indexing outside the image, and the clamp keeps int() defined.
  if (!std::isfinite(u)) u = 0.0f;
  if (w == Wrap::Repeat) u -= std::floor(u);
  const float f = std::clamp(u * n - 0.5f, -1.0f, float(n)), fl = std::floor(f);
  frac = f - fl;
  i0 = int(fl);
  i1 = i0 + 1;
  if (w == Wrap::Repeat) {
    if (i0 < 0) i0 += n;
    if (i1 >= n) i1 -= n;
  } else {
    i0 = std::clamp(i0, 0, n - 1);
    i1 = std::clamp(i1, 0, n - 1);
  }
}
// GL_LINEAR on one image at uv, each axis wrapped its way.
inline glm::vec3 bilinearAt(const Image& l, glm::vec2 uv, Wrap s, Wrap t) {
  int i0, i1, j0, j1;
  float a, b;
  axisTexels(uv.x, l.width, s, i0, i1, a);
  axisTexels(uv.y, l.height, t, j0, j1, b);
  const glm::vec3* r0 = &l.pixels[size_t(j0) * l.width];
  const glm::vec3* r1 = &l.pixels[size_t(j1) * l.width];
  return (1 - b) * ((1 - a) * r0[i0] + a * r0[i1]) + b * ((1 - a) * r1[i0] + a * r1[i1]);
}

struct Texture2D {
  std::vector<Image> levels;  // levels[0] is the base; each next is half the size (at least 1)
  Wrap wrapS = Wrap::Repeat, wrapT = Wrap::ClampToEdge;
  TexelFormat format = TexelFormat::Rgba32f;

  // Builds the mip chain by area-weighted box reduction (exact 2x2 averages for even sizes,
  // fractional coverage for odd ones), as far as 1x1 when mipmapped.
  static Texture2D fromImage(Image base, Wrap s, Wrap t, bool mipmapped);

  int width() const { return levels.empty() ? 0 : levels[0].width; }
  int height() const { return levels.empty() ? 0 : levels[0].height; }
  int maxLevel() const { return int(levels.size()) - 1; }
  size_t bytes() const;  // as uploaded (format), all levels

  glm::vec3 texel(int level, int i, int j) const;     // with wrap applied
  glm::vec3 bilinear(int level, glm::vec2 uv) const;  // GL_LINEAR within one level
  // textureLod(): lod <= 0 magnifies (bilinear level 0), else trilinear between levels.
  glm::vec3 sampleLod(glm::vec2 uv, float lod) const;
};

// GL's scale factor rho (spec eq. 8.7, isotropic: the larger of the two footprint axes) for
// texture-coordinate derivatives, and lambda = log2(rho) clamped to the texture's levels.
float lodFromUvDerivatives(glm::vec2 dUVdx, glm::vec2 dUVdy, glm::vec2 size, int maxLevel);

// Area-weighted resize of an image to w x h (used for mip levels).
Image boxResize(const Image& src, int w, int h);

// Level 0 of t sampled bilinearly (GL rules, t's wrap) at the centres of a factor x finer grid:
// the continuous radiance a reference integrates, on more points (factor 1: level 0 itself).
Image bilinearUpsample(const Texture2D& t, int factor);

// The upsampling factor of a brute-force reference at a sample multiplier `quality`
// (ShadeInputs::referenceQuality): about sqrt(quality) per axis, at least 1.
int referenceUpsampling(int quality);

}  // namespace shadelab
