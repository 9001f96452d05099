// The split sum's DFG table drawn on the object: (A, B) at the pixel's n.v and the chosen roughness.
// C++ twin: src/inspect/dfg_table.cpp.
//   colour = (A, B, 0) | (A + B) grey | diverging((table - exact) / scale), (A, B) = DFG(n.v, roughness)
#include "brdf/dfg.glsl"
#include "common/colormap.glsl"

uniform float u_roughness;
uniform int u_size;           // precompute: the table's side
uniform int u_depth;          // precompute: 8-bit, half or float
uniform int u_show;           // SHOW_A_AND_B, SHOW_ALBEDO (A + B) or SHOW_ERROR (against the exact values)
uniform float u_error_scale;  // show = error: the colour range, +- this
uniform sampler2D u_dfgTable;  // precomputed: the table as the split sum reads it
uniform sampler2D u_dfgExact;  // precomputed: float, 192^2, the quadrature at 48 nodes

vec3 dfgTable(float nv, float roughness, int show, float scale) {
  vec2 ab = textureLod(u_dfgTable, dfgTableUv(nv, roughness, vec2(textureSize(u_dfgTable, 0))), 0.0).rg;
  if (show == SHOW_A_AND_B) return vec3(ab, 0.0);
  if (show == SHOW_ALBEDO) return vec3(ab.x + ab.y);
  vec2 exact = textureLod(u_dfgExact, dfgTableUv(nv, roughness, vec2(textureSize(u_dfgExact, 0))), 0.0).rg;
  // The larger of the two channels' errors, with its sign.
  vec2 d = ab - exact;
  float e = abs(d.x) >= abs(d.y) ? d.x : d.y;
  return divergingColor(e / scale);
}

vec3 shade(Surface s) { return dfgTable(dot(s.normal, s.view), u_roughness, u_show, u_error_scale); }
