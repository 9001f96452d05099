// Irradiance map: E precomputed over a lat-long grid of normals, looked up by the normal.
// C++ twin: src/irradiance/irradiance_map.cpp. Miller & Hoffman 1984; Greene 1986; RTR 4th ed. §10.6.1:
//   E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per normal, bilinear lookup at level 0
// Texel rows sit at theta = j pi / (h - 1) (poles included), columns as the environment's.
uniform int u_height;      // map height in texels (width 2 x height); used on the CPU
uniform int u_method;      // 0 brute force, 1 SH, 2 downsampled brute force; used on the CPU
uniform int u_source_height;  // method 2's source rows; used on the CPU
uniform int u_sh_order;    // the fast path's SH order; used on the CPU
uniform sampler2D u_irradianceMap;  // precomputed, in the environment map's frame

// Rows at theta = j pi / (h - 1): the first and last rows sit on the poles.
vec2 mapUv(vec3 dMap, float h) {
  vec2 uv = equirectDirToUv(dMap);
  return vec2(uv.x, (uv.y * (h - 1.0) + 0.5) / h);
}

vec3 irradianceMap(vec3 n) {
  float h = float(textureSize(u_irradianceMap, 0).y);
  return textureLod(u_irradianceMap, mapUv(u_envFromWorld * n, h), 0.0).rgb;
}

vec3 shade(Surface s) { return irradianceMap(s.normal); }
