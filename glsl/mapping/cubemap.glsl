// Cube map texel solid angle where a direction lands (the GPU samples a GL cube texture).
// C++ twin: src/mapping/cubemap.cpp. A texel of an n x n face at face point (x, y) subtends
// about (2/n)^2 / (1 + x^2 + y^2)^(3/2).
float cubeTexelSolidAngleAt(vec3 d, float n) {
  vec3 a = abs(d);
  float ma = max(a.x, max(a.y, a.z));
  float q = dot(d, d) / (ma * ma);  // 1 + x^2 + y^2 on the unit-distance face
  return (4.0 / (n * n)) / (q * sqrt(q));
}
