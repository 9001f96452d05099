// The accurate glossy chain's lookup in a 2D layout (equirect, paraboloid) at uv, each lobe read
// by Catmull-Rom. C++ twin: glossy::lobeMapLookup and glossy::catmullRomTap (src/glossy/lobe_map.cpp);
// which lobes: glsl/glossy/lobe_blend.glsl.
#include "glossy/lobe_blend.glsl"

uniform sampler2D u_mirrorMap;     // precomputed: the source in the layout at the base size
uniform sampler2D u_lobeMaps0;     // precomputed: the sharp group's sub-chains
uniform sampler2D u_lobeMaps1;
uniform sampler2D u_lobeMaps2;
uniform sampler2D u_lobeMaps3;
uniform sampler2D u_lobeMaps4;     // precomputed: the wide group's
uniform sampler2D u_lobeMaps5;
uniform sampler2D u_lobeMaps6;
uniform sampler2D u_lobeMaps7;

// Level 0's size of the mirror, then of each sub-chain (w, h, 0). From uniforms, not textureSize:
// llvmpipe's textureSize gave wrong sizes on the object's silhouette (2 x 2 pixel quads partly
// off the object), 100% off there against the twin.
uniform vec3 u_lobeMapSizes[9];  // precomputed

// Sub-chain sub (-1: the mirror) at one level: its size (GL's floor halving), and a texel.
ivec2 lobeMapSize(int sub, int level) { return max(ivec2(u_lobeMapSizes[sub + 1].xy) >> level, ivec2(1)); }

vec3 lobeMapFetch(int sub, ivec2 p, int level) {
  if (sub < 0) return texelFetch(u_mirrorMap, p, level).rgb;
  if (sub == 0) return texelFetch(u_lobeMaps0, p, level).rgb;
  if (sub == 1) return texelFetch(u_lobeMaps1, p, level).rgb;
  if (sub == 2) return texelFetch(u_lobeMaps2, p, level).rgb;
  if (sub == 3) return texelFetch(u_lobeMaps3, p, level).rgb;
  if (sub == 4) return texelFetch(u_lobeMaps4, p, level).rgb;
  if (sub == 5) return texelFetch(u_lobeMaps5, p, level).rgb;
  if (sub == 6) return texelFetch(u_lobeMaps6, p, level).rgb;
  return texelFetch(u_lobeMaps7, p, level).rgb;
}

// Texel (i, j); across the poles (a lat-long) a row past the top or bottom edge is the row
// across the pole, half a turn round; else the edge is clamped.
vec3 mapTexel(int sub, int level, ivec2 n, int i, int j, bool poles) {
  if (poles && (j < 0 || j >= n.y)) {
    j = j < 0 ? -1 - j : 2 * n.y - 1 - j;
    i += n.x / 2;
  }
  if (poles) {
    // i is in [-2, 2 n.x): GLSL's % is undefined for a negative operand.
    if (i < 0) i += n.x;
    if (i >= n.x) i -= n.x;
  } else {
    i = clamp(i, 0, n.x - 1);
  }
  return lobeMapFetch(sub, ivec2(i, clamp(j, 0, n.y - 1)), level);
}

// Catmull-Rom weights at fraction f: Keys 1981, "Cubic convolution interpolation for digital
// image processing", a = -1/2.
vec4 catmullRomWeights(float f) {
  float f2 = f * f, f3 = f2 * f;
  return vec4(-0.5 * f3 + f2 - 0.5 * f, 1.5 * f3 - 2.5 * f2 + 1.0, -1.5 * f3 + 2.0 * f2 + 0.5 * f, 0.5 * f3 - 0.5 * f2);
}

vec3 catmullRomTap(int sub, int level, vec2 uv, bool poles) {
  ivec2 n = lobeMapSize(sub, level);
  float x = uv.x * float(n.x) - 0.5, y = uv.y * float(n.y) - 0.5;
  float fx = floor(x), fy = floor(y);
  int i = int(fx), j = int(fy);
  vec4 wx = catmullRomWeights(x - fx), wy = catmullRomWeights(y - fy);
  vec3 sum = vec3(0.0);
  for (int b = 0; b < 4; ++b) {
    vec3 row = vec3(0.0);
    for (int a = 0; a < 4; ++a) row += wx[a] * mapTexel(sub, level, n, i - 1 + a, j - 1 + b, poles);
    sum += wy[b] * row;
  }
  return max(sum, vec3(0.0));  // the cubic's overshoot beside a bright texel
}

// poles: the layout is a lat-long (rows continue across the poles).
vec3 lobeMapLookup(vec2 uv, float e, bool poles) {
  LobeBlend b = lobeBlend(e);
  vec3 a = catmullRomTap(b.sub0, int(b.level0), uv, poles);
  vec3 z = catmullRomTap(b.sub1, int(b.level1), uv, poles);
  return (a + b.t * (z - a)) * u_lobeUnscale;
}
