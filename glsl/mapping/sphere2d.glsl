// Maps of the sphere onto one 2D image, and each one's texel solid angle where a direction
// lands (for the footprint LOD). C++ twin: src/mapping/sphere2d.cpp (formulas and citations there).
#include "common/constants.glsl"

float signNZ(float v) { return v >= 0.0 ? 1.0 : -1.0; }

// Dual paraboloid (Heidrich & Seidel 1998): front half (our -Z) left, back half right.
vec2 paraboloidDirToUv(vec3 d) {
  vec3 f = normalize(vec3(d.x, d.y, -d.z));
  bool front = f.z >= 0.0;
  float z = front ? f.z : -f.z;
  float x = front ? f.x : -f.x;
  vec2 p = vec2(x, f.y) / (1.0 + z);
  vec2 st = vec2(0.5 * p.x + 0.5, -0.5 * p.y + 0.5);
  return vec2((front ? 0.0 : 0.5) + 0.5 * st.x, st.y);
}
// dOmega = 4 dA / (1 + |p|^2)^2, a texel of an n x n half is (2/n)^2 in p.
float paraboloidTexelSolidAngleAt(vec3 d, float n) {
  vec3 f = normalize(vec3(d.x, d.y, -d.z));
  float z = abs(f.z);
  float q = (1.0 - z) / (1.0 + z);  // |p|^2 = (x^2 + y^2) / (1 + z)^2
  return 4.0 * (4.0 / (n * n)) / ((1.0 + q) * (1.0 + q));
}

// Octahedral (Engelhardt & Dachsbacher 2008), +Y at the centre.
vec2 octahedralDirToUv(vec3 d) {
  vec3 o = vec3(d.x, d.z, d.y);
  vec2 p = o.xy / (abs(o.x) + abs(o.y) + abs(o.z));
  if (o.z < 0.0) p = vec2((1.0 - abs(p.y)) * signNZ(p.x), (1.0 - abs(p.x)) * signNZ(p.y));
  return 0.5 * p + 0.5;
}
// dOmega = dA_p / |o|^3 with o on |x| + |y| + |z| = 1.
float octahedralTexelSolidAngleAt(vec3 d, float n) {
  vec3 o = d / (abs(d.x) + abs(d.y) + abs(d.z));
  float l = length(o);
  return (4.0 / (n * n)) / (l * l * l);
}

// The equal-area maps: the same everywhere (n: the layout's height).
float octahedralEqualAreaTexelSolidAngleAt(vec3 d, float n) { return 4.0 * PI / (n * n); }
float sinusoidalTexelSolidAngleAt(vec3 d, float n) { return PI * PI / (n * n); }
float sphereMapTexelSolidAngleAt(vec3 d, float n) { return 16.0 / (n * n); }

// Equal-area octahedral (Clarberg 2008).
vec2 octahedralEqualAreaDirToUv(vec3 d) {
  vec3 o = normalize(vec3(d.x, d.z, d.y));
  float r = sqrt(max(0.0, 1.0 - abs(o.z)));
  float phi = atan(abs(o.y), abs(o.x));
  float av = 2.0 * r * phi / PI;
  float au = r - av;
  if (o.z < 0.0) { float t = au; au = 1.0 - av; av = 1.0 - t; }
  return 0.5 * vec2(au * signNZ(o.x), av * signNZ(o.y)) + 0.5;
}

// Sinusoidal equal-area: x = lambda cos(phi), y = phi; every texel (2 pi / w)(pi / h).
vec2 sinusoidalDirToUv(vec3 d) {
  d = normalize(d);
  float lat = atan(d.y, sqrt(d.x * d.x + d.z * d.z));
  float lon = atan(d.x, -d.z);
  float x = lon * cos(lat);
  return vec2((x + PI) / (2.0 * PI), (0.5 * PI - lat) / PI);
}

// Sphere map (GL_SPHERE_MAP), r in the map's frame; every texel 4 (2/n)^2.
vec2 sphereMapDirToUv(vec3 r) {
  r = normalize(r);
  float m = max(2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)), 1e-20);
  return vec2(r.x / m + 0.5, -r.y / m + 0.5);
}
