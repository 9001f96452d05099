// Octahedral irradiance map: E precomputed at the normal through each texel centre of an n x n
// octahedral map (+Y at the centre, the lower half folded out), looked up by the normal at
// level 0. C++ twin: src/irradiance/irradiance_octahedral.cpp. Engelhardt & Dachsbacher 2008
// (the map); Miller & Hoffman 1984; RTR 4th ed. §10.6.1:
//   E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per octahedral texel centre (n x n), bilinear lookup
// One square texture, no pole rows and no cube faces; the creases and the folded edges are
// where bilinear filtering mixes texels that are not neighbours on the sphere.
#include "mapping/sphere2d.glsl"

uniform int u_size;        // map side n in texels; used on the CPU
uniform int u_method;      // 0 brute force, 1 SH; used on the CPU
uniform int u_sh_order;    // method 1's SH order; used on the CPU
uniform sampler2D u_irradianceOctahedral;  // precomputed, in the environment map's frame

vec3 irradianceOctahedral(vec3 n) {
  return textureLod(u_irradianceOctahedral, octahedralDirToUv(u_envFromWorld * n), 0.0).rgb;
}

vec3 shade(Surface s) { return irradianceOctahedral(s.normal); }
