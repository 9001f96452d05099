// A one-sided disc light. C++ twin: src/scene/lights/disc.cpp (same names).

// Frostbite 2014 §4.7.2: E_L = pi L r^2/(r^2 + d^2) max(m.(-l), 0), exact on the disc's axis.
vec3 discCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  float r2 = L.radius * L.radius;
  return r2 > 0.0 ? PI * L.emission * (r2 / (r2 + d2)) * max(dot(L.direction, -l), 0.0) : vec3(0.0);
}

bool discIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {
  float dn = dot(rd, L.direction);
  t = 0.0;
  radiance = dn > 0.0 ? vec3(0.0) : L.emission;  // the unlit back is black
  if (!(abs(dn) > 1e-8)) return false;
  t = dot(L.position - ro, L.direction) / dn;
  vec3 q = ro + t * rd - L.position;
  return t > 1e-4 && dot(q, q) <= L.radius * L.radius;
}
