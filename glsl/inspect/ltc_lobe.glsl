// The lobe LTC fits, drawn over the hemisphere of directions: the pixel's normal is a direction w
// of the lobe's frame (n = +Z, the view leaning towards +X). C++ twin: src/inspect/ltc_lobe.cpp.
//   colour = red(f / peak): f = f_GGX(v, w) (n.w) | A D_o(M^-1 w / |M^-1 w|) |M^-1| / |M^-1 w|^3 | D_o(w) = max(w.z, 0) / pi;
//   difference: diverging((LTC - GGX) / (scale peak))
#include "brdf/ggx_microfacet.glsl"
#include "brdf/ltc_table.glsl"
#include "common/colormap.glsl"

uniform float u_roughness;
uniform float u_view_angle;   // degrees from n
uniform int u_show;           // SHOW_GGX, SHOW_LTC, SHOW_COSINE (the clamped cosine) or SHOW_DIFFERENCE (LTC - GGX)
uniform float u_range;        // the colour map's top, in GGX peaks (the cosine: in its own peak)
uniform float u_error_scale;  // show = difference: +- this many GGX peaks
uniform int u_table_size;     // which table (precompute)
uniform int u_precision;      // half or float table (precompute)
uniform float u_lobePeak;     // precomputed: GGX's f_s cos at its maximum, in double

float ltcLobeGgx(vec3 w, vec3 v, float alpha) {
  return ggxSpecular(vec3(0.0, 0.0, 1.0), v, w, vec3(1.0), alpha).x * max(w.z, 0.0);
}

// The fitted lobe A D(w): the clamped cosine at M^-1 w, times the transform's Jacobian.
float ltcLobeFitted(vec3 w, mat3 inv, float amplitude) {
  vec3 wo = inv * w;
  float len = length(wo);
  if (!(len > 0.0)) return 0.0;
  return amplitude * max(wo.z / len, 0.0) / PI * abs(determinant(inv)) / (len * len * len);
}

vec3 ltcLobe(vec3 w, float roughness, float viewAngle, int show, float range, float errorScale, float peak) {
  float theta = viewAngle * (PI / 180.0);
  if (show == SHOW_COSINE) return divergingColor(max(w.z, 0.0) / range);
  vec3 v = vec3(sin(theta), 0.0, cos(theta));
  float ggxValue = ltcLobeGgx(w, v, alphaFromRoughness(roughness));
  if (show == SHOW_GGX) return divergingColor(ggxValue / (range * peak));
  vec3 dnf;
  mat3 inv = ltcLookup(roughness, v.z, dnf);
  float fitted = ltcLobeFitted(w, inv, dnf.y);
  if (show == SHOW_LTC) return divergingColor(fitted / (range * peak));
  return divergingColor((fitted - ggxValue) / (errorScale * peak));
}

vec3 shade(Surface s) {
  return ltcLobe(s.normal, u_roughness, u_view_angle, u_show, u_range, u_error_scale, u_lobePeak);
}
