// L1 SH with Geomerics' non-linear reconstruction. C++ twin: src/irradiance/l1_nonlinear.cpp.
// Hazel & Doran (Geomerics), "Reconstructing diffuse lighting from L1 SH"; Hazel 2017:
//   E(n) = pi R0 (a + (1 - a)(p + 1) q^p), q = (1 + n.R1/|R1|) / 2, p = 1 + 2 |R1|/R0,
//   a = (1 - |R1|/R0) / (1 + |R1|/R0); R0 = (1/4pi) int L dw, R1 = (1/4pi) int w L dw, per channel
uniform vec3 u_l1Moments[4];  // R0, then R1's lab x, y, z, RGB each (precomputed)

float l1NonLinear(float r0, vec3 r1, vec3 n) {
  if (!(r0 > 0.0)) return 0.0;
  float len = length(r1);
  if (len <= 1e-7 * r0) return PI * r0;
  float r = min(len / r0, 1.0);
  float q = clamp(0.5 * (1.0 + dot(r1 / len, n)), 0.0, 1.0);
  float p = 1.0 + 2.0 * r, a = (1.0 - r) / (1.0 + r);
  return PI * r0 * (a + (1.0 - a) * (p + 1.0) * pow(q, p));
}

vec3 l1Irradiance(vec3 n) {
  return vec3(l1NonLinear(u_l1Moments[0].r, vec3(u_l1Moments[1].r, u_l1Moments[2].r, u_l1Moments[3].r), n),
              l1NonLinear(u_l1Moments[0].g, vec3(u_l1Moments[1].g, u_l1Moments[2].g, u_l1Moments[3].g), n),
              l1NonLinear(u_l1Moments[0].b, vec3(u_l1Moments[1].b, u_l1Moments[2].b, u_l1Moments[3].b), n));
}

vec3 shade(Surface s) { return l1Irradiance(s.normal); }
