// The lab's fitted LTC tables (media/ltc/, `shadelab ltc fit`) as the shaders read them.
// C++ twin: src/brdf/ltc_table.cpp (ltcLookup; the layout in brdf/ltc_table.h).
uniform sampler2D u_ltcMatrix;     // (a, b, c) of M^-1
uniform sampler2D u_ltcAmplitude;  // (d, A, A_F)

// M^-1 (scaled to (y, y) = 1) at (roughness, n.v), and (d, A, A_F) in dnf: the bilinear lookup at
// u = r (n - 1)/n + 0.5/n, v = sqrt(1 - n.v) likewise.
mat3 ltcLookup(float roughness, float nv, out vec3 dnf) {
  float size = float(textureSize(u_ltcMatrix, 0).x);
  vec2 uv = vec2(roughness, sqrt(1.0 - clamp(nv, 0.0, 1.0))) * ((size - 1.0) / size) + 0.5 / size;
  vec3 abc = textureLod(u_ltcMatrix, uv, 0.0).rgb;
  dnf = textureLod(u_ltcAmplitude, uv, 0.0).rgb;
  // M^-1 = [[a, 0, b], [0, 1, 0], [c, 0, d]] (columns below).
  return mat3(vec3(abc.x, 0.0, abc.z), vec3(0.0, 1.0, 0.0), vec3(abc.y, 0.0, dnf.x));
}
