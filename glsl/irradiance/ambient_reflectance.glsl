// Ambient reflectance R_A(v): the view-dependent ambient term. C++ twin:
// src/irradiance/ambient_reflectance.cpp. RTR 4th ed. §10.6; normalised Phong (Lafortune &
// Willems 1994) and Blinn-Phong (RTR §7.8.1):
//   L_o(v) = R_A(v) L_A, R_A(v) = int f(l, v) cos theta_i dw_i = rho_d + rho_s T(n.v, s); T tabulated
uniform int u_brdf;          // 0 Lambert, 1 Phong, 2 Blinn-Phong
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform float u_exponent;
uniform bool u_ambient_from_env;
uniform vec3 u_ambient_radiance;
uniform vec3 u_envMeanRadiance;  // precomputed
uniform sampler2D u_lobeTable;   // precomputed: r Phong, g Blinn-Phong; cos theta_v x log2(1 + s)
uniform float u_lobeMaxExponent; // precomputed: the table's last row (kMaxExponent in the twin)

// The table's cells are its texture size and its last row a uniform: both come from the twin.
vec2 tableUv(float cosV, float exponent) {
  vec2 cells = vec2(textureSize(u_lobeTable, 0));
  float t = log2(1.0 + exponent) / log2(1.0 + u_lobeMaxExponent);
  return vec2((cosV * (cells.x - 1.0) + 0.5) / cells.x, (t * (cells.y - 1.0) + 0.5) / cells.y);
}

vec3 ambientReflectance(int brdf, vec3 diffuse, vec3 specular, float exponent, vec3 n, vec3 v) {
  if (brdf == 0) return diffuse;
  vec3 t = textureLod(u_lobeTable, tableUv(clamp(dot(n, v), 0.0, 1.0), exponent), 0.0).rgb;
  return diffuse + specular * (brdf == 1 ? t.r : t.g);
}

vec3 shade(Surface s) {
  vec3 la = u_ambient_from_env ? u_envMeanRadiance : u_ambient_radiance;
  return ambientReflectance(u_brdf, u_diffuse, u_specular, u_exponent, s.normal, s.view) * la;
}
