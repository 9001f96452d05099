// Light vector: the scene's lights reduced at each point to one vector e(p) (per colour
// channel, or one direction and a colour), E(p, n) = max(n.e(p), 0). C++ twin:
// src/lighting/light_vector.cpp. The seed (RTR 4th ed. §10.1):
//   e(p) = sum_k E_Lk l_k,  E(p, n) = n . e(p)
#include "scene/lights.glsl"

uniform bool u_per_channel;

const vec3 LUMA = vec3(0.2126, 0.7152, 0.0722);  // Rec. 709 luminance weights

// RTR 4th ed. §10.1: the summed light vector per channel (rows: r, g, b), clamped dot.
vec3 lightVectorIrradiance(vec3 n, vec3 eR, vec3 eG, vec3 eB) {
  return max(vec3(dot(n, eR), dot(n, eG), dot(n, eB)), vec3(0.0));
}

vec3 shade(Surface s) {
  vec3 eR = vec3(0.0), eG = vec3(0.0), eB = vec3(0.0), e = vec3(0.0), colour = vec3(0.0);
  float luma = 0.0;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    vec3 l;
    vec3 el = lightCentreIrradiance(lightAt(i), s.position, s.normal, l);
    eR += el.r * l;
    eG += el.g * l;
    eB += el.b * l;
    float y = dot(el, LUMA);
    e += y * l;
    colour += el;
    luma += y;
  }
  if (u_per_channel) return lightVectorIrradiance(s.normal, eR, eG, eB);
  // One luminance-weighted vector and the lights' mean colour: one dot product per point.
  return (luma > 0.0 ? colour / luma : vec3(0.0)) * max(dot(s.normal, e), 0.0);
}
