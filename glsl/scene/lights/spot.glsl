// A spot light: a point light inside a cone, E = I/d^2 cos(theta) within the cone's half angle
// of the axis, 0 outside. C++ twin: src/scene/lights/spot.cpp (same names).

bool spotInCone(Light L, vec3 away) { return dot(away, L.direction) >= cos(radians(spotCone(L))) * length(away); }

vec3 spotCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  return d2 > 1e-20 && spotInCone(L, -toLight) ? L.emission / d2 : vec3(0.0);
}
