// Irradiance cube: E precomputed for the normal through each texel of a 6 x n^2 cube, looked up
// by the normal with seamless cube filtering. C++ twin: src/irradiance/irradiance_cube.cpp.
// Greene 1986 (cube environment maps); Miller & Hoffman 1984; RTR 4th ed. §10.6.1:
//   E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per cube texel centre (6 n^2), seamless bilinear lookup
uniform int u_size;        // face side in texels; used on the CPU
uniform int u_method;      // 0 brute force, 1 SH; used on the CPU
uniform int u_sh_order;    // method 1's SH order; used on the CPU
uniform samplerCube u_irradianceCube;  // precomputed, in the environment map's frame

vec3 irradianceCubeLookup(vec3 n) { return textureLod(u_irradianceCube, u_envFromWorld * n, 0.0).rgb; }

vec3 shade(Surface s) { return irradianceCubeLookup(s.normal); }
