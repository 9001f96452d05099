// The scene's sphere and disc lights drawn as what they are: emissive shapes the camera sees.
// C++ twin: src/scene/light_shapes.cpp (same names).
#include "scene/lights.glsl"

// The nearest sphere or disc light along the ray closer than tMax: its radiance (a disc's
// unlit back is black). Point and directional lights have no surface to draw.
bool nearestLightSurface(vec3 ro, vec3 rd, float tMax, out vec3 radiance) {
  radiance = vec3(0.0);
  bool found = false;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    Light L = lightAt(i);
    float t = 0.0;
    bool hit = false;
    if (L.kind == LIGHT_SPHERE) hit = intersectSphere(ro, rd, L.position, L.radius, t);
    else if (L.kind == LIGHT_DISC) {
      float dn = dot(rd, L.direction);
      if (abs(dn) > 1e-8) {
        t = dot(L.position - ro, L.direction) / dn;
        vec3 q = ro + t * rd - L.position;
        hit = t > 1e-4 && dot(q, q) <= L.radius * L.radius;
      }
    }
    if (hit && t < tMax) {
      tMax = t;
      found = true;
      radiance = (L.kind == LIGHT_DISC && dot(rd, L.direction) > 0.0) ? vec3(0.0) : L.emission;
    }
  }
  return found;
}
