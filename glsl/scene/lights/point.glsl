// A point light: E = I/d^2 cos(theta). C++ twin: src/scene/lights/point.cpp (same names).

vec3 pointCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  return d2 > 1e-20 ? L.emission / d2 : vec3(0.0);
}
