// A rectangle light: a polygon of its four corners (packed as its vertices), so its functions
// are the polygon's. C++ twin: src/scene/lights/rect.cpp.

vec3 rectCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) { return polygonCentreIrradiance(L, p, n, l); }

bool rectIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {
  return polygonIntersect(L, ro, rd, t, radiance);
}
