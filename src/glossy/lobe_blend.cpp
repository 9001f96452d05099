// Where the accurate glossy chain looks up exponent e: two neighbouring lobes and the weight of
// the second. GLSL twin: glsl/glossy/lobe_blend.glsl; the layout in lobe_chain.h.
#include "glossy/lobe_chain.h"

#include <algorithm>
#include <cmath>

namespace shadelab::glossy {

LobeBlend lobeBlend(float e, float topExponent, int interleave, int count, int wideFrom) {
  // x: the lobe index of e, continuous; x in [-1, 0) blends the mirror (x = -1) with lobe 0.
  const float x = std::clamp(float(interleave) * 0.5f * std::log2(topExponent / e), -1.0f, float(count - 1));
  const auto place = [&](int j, int& sub, float& level) {
    const bool wide = j >= wideFrom;
    const int i = wide ? j - wideFrom : j;
    sub = i % interleave + (wide ? interleave : 0), level = float(i / interleave);
  };
  LobeBlend b{};
  if (x < 0.0f) {
    b.sub0 = -1, place(0, b.sub1, b.level1), b.t = 1.0f + x;
    return b;
  }
  const int j = std::min(int(std::floor(x)), count - 2);
  place(j, b.sub0, b.level0), place(j + 1, b.sub1, b.level1), b.t = x - float(j);
  return b;
}

}  // namespace shadelab::glossy
