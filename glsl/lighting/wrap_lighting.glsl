// Wrap lighting: the cosine "wrapped" past the terminator, for the scene's lights each seen as
// at its centre. C++ twin: src/lighting/wrap_lighting.cpp. The seed (RTR 4th ed. §10.1):
//   E = sum_k E_Lk max((cos theta_ik + c_wrap) / (1 + c_wrap), 0)
#include "scene/lights.glsl"

uniform float u_c_wrap;  // > -1, checked by the config

// RTR 4th ed. §10.1 (wrap lighting, as used for subsurface in GPU Gems ch. 16, Green 2004).
float wrapCosine(float cosTheta, float cWrap) {
  return max((cosTheta + cWrap) / (1.0 + cWrap), 0.0);
}

vec3 shade(Surface s) {
  vec3 sum = vec3(0.0);
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    vec3 l;
    vec3 e = lightCentreIrradiance(lightAt(i), s.position, s.normal, l);
    sum += e * wrapCosine(dot(s.normal, l), u_c_wrap);
  }
  return sum;
}
