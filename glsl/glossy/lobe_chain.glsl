// The accurate glossy chain's lookup on cube faces. C++ twin: glossy::lobeChainLookup
// (src/glossy/lobe_chain.cpp); which lobes: glsl/glossy/lobe_blend.glsl.
#include "glossy/lobe_blend.glsl"

uniform samplerCube u_mirror;      // precomputed: the source at the base size
uniform samplerCube u_lobes0;      // precomputed: the sharp group's sub-chains
uniform samplerCube u_lobes1;
uniform samplerCube u_lobes2;
uniform samplerCube u_lobes3;
uniform samplerCube u_lobes4;      // precomputed: the wide group's
uniform samplerCube u_lobes5;
uniform samplerCube u_lobes6;
uniform samplerCube u_lobes7;

vec3 lobeTap(int sub, vec3 d, float level) {
  if (sub == 0) return textureLod(u_lobes0, d, level).rgb;
  if (sub == 1) return textureLod(u_lobes1, d, level).rgb;
  if (sub == 2) return textureLod(u_lobes2, d, level).rgb;
  if (sub == 3) return textureLod(u_lobes3, d, level).rgb;
  if (sub == 4) return textureLod(u_lobes4, d, level).rgb;
  if (sub == 5) return textureLod(u_lobes5, d, level).rgb;
  if (sub == 6) return textureLod(u_lobes6, d, level).rgb;
  return textureLod(u_lobes7, d, level).rgb;
}

vec3 lobeChainLookup(vec3 dir, float e) {
  LobeBlend b = lobeBlend(e);
  vec3 a = b.sub0 < 0 ? textureLod(u_mirror, dir, 0.0).rgb : lobeTap(b.sub0, dir, b.level0);
  vec3 z = lobeTap(b.sub1, dir, b.level1);
  return (a + b.t * (z - a)) * u_lobeUnscale;
}
