// The scene's lights drawn as what they are: emissive shapes the camera sees (each kind's
// <name>Intersect). C++ twin: nearestLightSurface() in src/scene/lights.cpp.
#include "scene/lights.glsl"

// The nearest drawn light along the ray closer than tMax: its radiance.
bool nearestLightSurface(vec3 ro, vec3 rd, float tMax, out vec3 radiance) {
  radiance = vec3(0.0);
  bool found = false;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    float t;
    vec3 seen;
    if (lightIntersect(lightAt(i), ro, rd, t, seen) && t < tMax) {
      tMax = t;
      found = true;
      radiance = seen;
    }
  }
  return found;
}
