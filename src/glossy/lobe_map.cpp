// The accurate glossy chain's lookup in a 2D layout (lat-long, dual paraboloid), each lobe read
// by Catmull-Rom. GLSL twin: glsl/glossy/lobe_map.glsl; the chain in lobe_chain.h.
#include "glossy/lobe_chain.h"

#include <algorithm>
#include <cmath>

namespace shadelab::glossy {

namespace {
// Texel (i, j) of a level; with REPEAT in s (a lat-long) a row past the top or bottom edge is
// the row across the pole, half a turn round; else the edge is clamped.
glm::vec3 mapTexel(const Texture2D& t, int level, int i, int j) {
  const Image& l = t.levels[size_t(level)];
  const bool poles = t.wrapS == Wrap::Repeat;
  if (poles && (j < 0 || j >= l.height)) j = j < 0 ? -1 - j : 2 * l.height - 1 - j, i += l.width / 2;
  i = poles ? ((i % l.width) + l.width) % l.width : std::clamp(i, 0, l.width - 1);
  return l.at(i, std::clamp(j, 0, l.height - 1));
}

// Catmull-Rom weights at fraction f: Keys 1981, "Cubic convolution interpolation for digital
// image processing", a = -1/2.
glm::vec4 catmullRomWeights(float f) {
  const float f2 = f * f, f3 = f2 * f;
  return {-0.5f * f3 + f2 - 0.5f * f, 1.5f * f3 - 2.5f * f2 + 1.0f, -1.5f * f3 + 2.0f * f2 + 0.5f * f, 0.5f * f3 - 0.5f * f2};
}
}  // namespace

glm::vec3 catmullRomTap(const Texture2D& t, int level, glm::vec2 uv) {
  const Image& l = t.levels[size_t(level)];
  const float x = uv.x * float(l.width) - 0.5f, y = uv.y * float(l.height) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const int i = int(fx), j = int(fy);
  const glm::vec4 wx = catmullRomWeights(x - fx), wy = catmullRomWeights(y - fy);
  glm::vec3 sum(0.0f);
  for (int b = 0; b < 4; ++b) {
    glm::vec3 row(0.0f);
    for (int a = 0; a < 4; ++a) row += wx[a] * mapTexel(t, level, i - 1 + a, j - 1 + b);
    sum += wy[b] * row;
  }
  return glm::max(sum, glm::vec3(0.0f));  // the cubic's overshoot beside a bright texel
}

glm::vec3 lobeMapLookup(const LobeChain& c, const mapping::MapSpec& map, glm::vec3 dir, float e) {
  const LobeBlend b = lobeBlend(e, float(c.topExponent), c.interleave, c.count, c.wideFrom);
  const glm::vec2 uv = map.dirToUv(dir);
  const glm::vec3 a = b.sub0 < 0 ? catmullRomTap(c.mirrorMap, 0, uv) : catmullRomTap(c.subMaps[size_t(b.sub0)], int(b.level0), uv);
  const glm::vec3 z = catmullRomTap(c.subMaps[size_t(b.sub1)], int(b.level1), uv);
  return (a + b.t * (z - a)) * c.unscale;
}

}  // namespace shadelab::glossy
