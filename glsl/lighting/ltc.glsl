// Linearly transformed cosines (Heitz, Dupuy, Hill, Neubelt 2016): GGX specular and Lambert diffuse
// from rect, polygon and disc lights by the lab's fitted tables (media/ltc/, `shadelab ltc fit`).
// C++ twin: src/lighting/ltc.cpp (the frame, the table layout and the horizon choices explained there).
//   L_o = c_amb L_A + sum_k L_k [rho FF(P_k) + (F0 (A - A_F) + A_F) FF(M^-1 P_k)],
//   FF(P) = -1/(2 pi) sum_edges acos(p_i.p_j) (p_i x p_j / |p_i x p_j|).z over P clipped to z > 0
#include "brdf/ltc_table.glsl"
#include "scene/lights.glsl"

uniform vec3 u_albedo;
uniform vec3 u_f0;
uniform float u_roughness;
uniform int u_horizon;     // HORIZON_CLIP, HORIZON_SPHERE_TABLE or HORIZON_SPHERE_ANALYTIC (three.js's fit)
uniform int u_table_size;  // which table (precompute)
uniform int u_precision;   // half or float table (precompute)
uniform int u_disc_sides;
uniform vec3 u_ambient_reflectance;
uniform vec3 u_ambient_radiance;
uniform sampler2D u_ltcSphere;     // the sphere's clipped over unclipped form factor

// theta n_hat for the edge (a, b): Lambert's edge term, its angle by atan2 (accurate near 0 and pi).
vec3 ltcEdge(vec3 a, vec3 b) {
  a = normalize(a);
  b = normalize(b);
  vec3 c = cross(a, b);
  float s = length(c);
  return s > 1e-7 ? c * (atan2Accurate(s, dot(a, b)) / s) : vec3(0.0);
}

// Vertex k of the light's polygon relative to p, in the frame `frame` (rows t1, t2, n) mapped by
// m: counter-clockwise seen from the lit side, reversed when p sees a two-sided light's back. A
// disc: the regular `sides`-gon of its area. Made on the fly: no arrays (indexed arrays made
// llvmpipe's compile take 20 s).
vec3 ltcVertex(Light L, int k, int count, bool reversed, vec3 p, mat3 toLocal) {
  int i = reversed ? count - 1 - k : k;
  vec3 q;
  if (L.kind == LIGHT_DISC) {
    vec3 m = L.direction;
    vec3 u = normalize(cross(abs(m.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0), m));
    vec3 v = cross(m, u);
    float step = 2.0 * PI / float(count);
    float r = L.radius * sqrt(step / sin(step));  // (sides/2) r'^2 sin(step) = pi r^2
    q = L.position + r * (cos(step * float(i)) * u + sin(step * float(i)) * v) - p;
  } else {
    q = lightVertex(L, i) - p;
  }
  return toLocal * q;
}

// The clamped cosine's form factor of the mapped polygon: clipped to z >= 0 as Sutherland and
// Hodgman would (each edge's part above, and the horizon segment from where it leaves to where it
// comes back), or unclipped through its vector form factor F taken for a sphere's.
float ltcFormFactor(Light L, int count, bool reversed, vec3 p, mat3 toLocal, int horizon) {
  vec3 whole = vec3(0.0), clipped = vec3(0.0), exitAt = vec3(0.0), entryAt = vec3(0.0);
  bool exited = false, entered = false;
  vec3 a = ltcVertex(L, 0, count, reversed, p, toLocal);
  for (int k = 0; k < count; ++k) {
    vec3 b = ltcVertex(L, k + 1 == count ? 0 : k + 1, count, reversed, p, toLocal);
    if (horizon != HORIZON_CLIP) {
      whole += ltcEdge(a, b);
    } else if (a.z >= 0.0 && b.z >= 0.0) {
      clipped += ltcEdge(a, b);
    } else if (a.z >= 0.0 || b.z >= 0.0) {
      vec3 x = a + (b - a) * (a.z / (a.z - b.z));
      if (a.z >= 0.0) {
        clipped += ltcEdge(a, x);
        exitAt = x;
        exited = true;
      } else {
        clipped += ltcEdge(x, b);
        if (exited) clipped += ltcEdge(exitAt, x);
        else entryAt = x;
        entered = !exited;
        exited = false;
      }
    }
    a = b;
  }
  if (horizon == HORIZON_CLIP) {
    if (entered && exited) clipped += ltcEdge(exitAt, entryAt);
    return max(clipped.z * (-1.0 / (2.0 * PI)), 0.0);
  }
  vec3 f = whole * (-1.0 / (2.0 * PI));
  float len = length(f);
  if (!(len > 0.0)) return 0.0;
  if (horizon == HORIZON_SPHERE_ANALYTIC) return max((len * len + f.z) / (len + 1.0), 0.0);
  float n = float(textureSize(u_ltcSphere, 0).x);
  vec2 uv = vec2(f.z / len * 0.5 + 0.5, min(len, 1.0));
  return len * textureLod(u_ltcSphere, uv * ((n - 1.0) / n) + 0.5 / n, 0.0).r;
}

vec3 ltcShadeLight(Light L, Surface s) {
  float side = dot(L.direction, s.position - L.position);
  bool front = side > 0.0;
  if (!front && !(L.twoSided && side < 0.0)) return vec3(0.0);  // its back, or edge-on in its plane: 0 (the twin says why)
  int count = L.kind == LIGHT_DISC ? u_disc_sides : L.vertexCount;
  if (count < 3) return vec3(0.0);
  vec3 n = s.normal;
  float nv = clamp(dot(n, s.view), 0.0, 1.0);
  vec3 t1 = s.view - n * dot(n, s.view);
  t1 = dot(t1, t1) > 1e-12 ? normalize(t1) : normalize(cross(abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0), n));
  vec3 t2 = cross(n, t1);
  vec3 dnf;
  mat3 inv = ltcLookup(u_roughness, nv, dnf);
  mat3 frame = transpose(mat3(t1, t2, n));  // world -> (t1, t2, n)
  float diffuse = ltcFormFactor(L, count, !front, s.position, frame, u_horizon);
  float specular = ltcFormFactor(L, count, !front, s.position, inv * frame, u_horizon);
  return u_albedo * diffuse + (u_f0 * (dnf.y - dnf.z) + dnf.z) * specular;
}

vec3 shade(Surface s) {
  vec3 sum = u_ambient_reflectance * u_ambient_radiance;
  for (int i = 0; i < u_lightCount; ++i) {
    Light L = lightAt(i);
    sum += L.emission * ltcShadeLight(L, s);
  }
  return sum;
}
