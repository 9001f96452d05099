// What the BRDF techniques under the scene's lights share (phong, blinn-phong, ggx): the
// material's uniforms and the sum over the lights, each seen at its centre (RTR 4th ed. §10.6
// for the ambient term). C++ twin: src/lighting/brdf_under_lights.h.
//   L_o(v) = c_amb L_A + sum_k f(l_k, v) E_Lk max(n.l_k, 0)
#include "scene/lights.glsl"

uniform vec3 u_albedo;
uniform vec3 u_specular;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;

// Each technique defines it: its BRDF f(l, v) at normal n with the material's uniforms.
vec3 brdfAt(vec3 n, vec3 v, vec3 l);

// ambient + sum_k f(l_k, v) E_k max(n.l_k, 0), f = brdfAt. Twin of sumOverLights() in
// brdf_under_lights.h.
vec3 sumOverLights(Surface s, vec3 ambient) {
  vec3 sum = ambient;
  for (int i = 0; i < MAX_LIGHTS; ++i) {
    if (i >= u_lightCount) break;
    vec3 l;
    vec3 e = lightCentreIrradiance(lightAt(i), s.position, s.normal, l);
    sum += brdfAt(s.normal, s.view, l) * e * max(dot(s.normal, l), 0.0);
  }
  return sum;
}
