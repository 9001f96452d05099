// Where the accurate glossy chain looks up exponent e (more lobes than resolutions). C++ twin:
// glossy::lobeBlend (src/glossy/lobe_blend.cpp); the layout in src/glossy/lobe_chain.h.
// Lobe j (e_j = e_0 4^(-j/4)) is level i / 4 of its group's sub-chain i % 4, i = j - the group's
// first lobe (sharp group: 0, wide group: u_lobeWideFrom); e between two lobes blends them
// linearly in log e, above e_0 lobe 0 with the mirror.
uniform float u_lobeWideFrom;      // precomputed: the first wide lobe
uniform float u_lobeTopExponent;   // precomputed: e_0
uniform float u_lobeCount;         // precomputed: the lobes
uniform float u_lobeUnscale;       // precomputed: the texels were stored times 1 / this (RGB9_E5's range)

const int kLobeInterleave = 4;

// Two lobes' sub-chains (sub0 = -1: the mirror) and levels, and the second's weight t.
struct LobeBlend {
  int sub0;
  int sub1;
  float level0;
  float level1;
  float t;
};

void lobePlace(int j, out int sub, out float level) {
  int wideFrom = int(u_lobeWideFrom);
  bool wide = j >= wideFrom;
  int i = wide ? j - wideFrom : j;
  sub = i % kLobeInterleave + (wide ? kLobeInterleave : 0);
  level = float(i / kLobeInterleave);
}

LobeBlend lobeBlend(float e) {
  float x = clamp(float(kLobeInterleave) * 0.5 * log2(u_lobeTopExponent / e), -1.0, u_lobeCount - 1.0);
  LobeBlend b;
  if (x < 0.0) {
    b.sub0 = -1;
    b.level0 = 0.0;
    lobePlace(0, b.sub1, b.level1);
    b.t = 1.0 + x;
    return b;
  }
  int j = min(int(floor(x)), int(u_lobeCount) - 2);
  lobePlace(j, b.sub0, b.level0);
  lobePlace(j + 1, b.sub1, b.level1);
  b.t = x - float(j);
  return b;
}
