// The accurate glossy chain's numbers as the shaders' uniforms (glsl/glossy/lobe_blend.glsl),
// written by glossy-cube's and glossy-map's precomputes and read back by their CPU twins.
#pragma once
#include "glossy/lobe_chain.h"
#include "technique/technique.h"

namespace shadelab::glossy {

inline void putLobeFloats(const LobeChain& c, Precomputed& out) {
  out.floats["u_lobeTopExponent"] = float(c.topExponent);
  out.floats["u_lobeCount"] = float(c.count);
  out.floats["u_lobeUnscale"] = c.unscale;
  out.floats["u_lobeWideFrom"] = float(c.wideFrom);
}

// The seed chain's precompute: the lobe uniforms are declared but unread.
inline void putUnusedLobeFloats(Precomputed& out) {
  LobeChain none;
  none.topExponent = 1, none.count = 2, none.unscale = 1, none.wideFrom = 1;
  putLobeFloats(none, out);
}

// A chain with pre's numbers and no textures (the caller moves them in).
inline LobeChain lobeChainOf(const Precomputed& pre) {
  LobeChain c;
  c.topExponent = pre.real("u_lobeTopExponent"), c.count = int(pre.real("u_lobeCount"));
  c.unscale = pre.real("u_lobeUnscale"), c.interleave = kShaderInterleave;
  c.wideFrom = int(pre.real("u_lobeWideFrom"));
  return c;
}

}  // namespace shadelab::glossy
