// A convex polygon light (and the rect, a polygon of four corners). C++ twin:
// src/scene/lights/polygon.cpp (same names). Its vertices: lightVertex(L, k), k < L.vertexCount;
// L.direction the lit side's normal, L.radius that of the disc of the same area.

// As a disc of the polygon's area at its centre (Frostbite 2014 §4.7.2's facing form, r^2 = A/pi):
// E_L = pi L r^2/(r^2 + d^2) max(m.(-l), 0), |m.l| when two-sided.
vec3 polygonCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {
  vec3 toLight = L.position - p;
  float d2 = dot(toLight, toLight);
  l = d2 > 1e-20 ? toLight / sqrt(d2) : n;
  float r2 = L.radius * L.radius;
  float facing = dot(L.direction, -l);
  return r2 > 0.0 ? PI * L.emission * (r2 / (r2 + d2)) * (L.twoSided ? abs(facing) : max(facing, 0.0)) : vec3(0.0);
}

bool polygonIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {
  float dn = dot(rd, L.direction);
  t = 0.0;
  radiance = dn > 0.0 && !L.twoSided ? vec3(0.0) : L.emission;  // an unlit back is black
  if (!(abs(dn) > 1e-8)) return false;
  t = dot(L.position - ro, L.direction) / dn;
  if (!(t > 1e-4)) return false;
  vec3 q = ro + t * rd;
  // Inside a convex polygon: on the inner side of every edge (counter-clockwise about m).
  for (int i = 0; i < MAX_LIGHT_VERTICES; ++i) {
    if (i >= L.vertexCount) break;
    vec3 a = lightVertex(L, i);
    vec3 b = lightVertex(L, i + 1 < L.vertexCount ? i + 1 : 0);
    if (dot(cross(b - a, q - a), L.direction) < 0.0) return false;
  }
  return L.vertexCount >= 3;
}
