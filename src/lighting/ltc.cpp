// Linearly transformed cosines (Heitz, Dupuy, Hill, Neubelt 2016): GGX specular and Lambert diffuse
// from rect, polygon and disc lights, by the lab's own fitted tables (brdf/ltc_table.h, `shadelab ltc fit`,
// media/ltc/). GLSL twin: glsl/lighting/ltc.glsl (same names).
//
// In the frame (t1, t2, n) of the view (t1 in the plane of n and v), the light's vertices q are
// mapped by M^-1 (the table's (a, b, c, d) at (roughness, sqrt(1 - n.v))); the specular is
// L (F0 (A - A_F) + A_F) times the clamped cosine's form factor of the mapped polygon, the diffuse
// rho L times the form factor of the polygon itself. The horizon, a choice: the polygon clipped to
// z > 0 (exact); or unclipped, its vector form factor F of length l taken for a sphere's (Heitz 2017,
// "Geometric derivation of the irradiance of polygonal lights": the horizon-clipped form factor of the
// sphere with that F, tabulated here from Snyder's closed form), or three.js's fit max((l^2 + F.z)/(l + 1), 0).
// A disc is the regular polygon of disc_sides sides and the same area.
#include <algorithm>
#include <cmath>
#include <string>

#include "brdf/ltc_table.h"
#include "core/conventions.h"
#include "core/error.h"
#include "lighting/ggx_lights_reference.h"
#include "scene/lights/sphere.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ltc {

extern const char* const kFormula =
    "L_o = c_amb L_A + sum_k L_k [rho FF(P_k) + (F0 (A - A_F) + A_F) FF(M^-1 P_k)], FF(P) = -1/(2 pi) sum_edges "
    "acos(p_i.p_j) (p_i x p_j / |p_i x p_j|).z over P clipped to z > 0 (or its vector form factor's sphere)";

namespace {

constexpr float kPi = conv::kPi;
// The `horizon` choice (GLSL: HORIZON_* of technique/choices.glsl).
enum class Horizon { Clip, SphereTable, SphereAnalytic };

struct Tables {
  const Texture2D *matrix, *amplitude, *sphere;
};

struct Material {
  glm::vec3 albedo, f0, ambient;
  float roughness;
  Horizon horizon;
  int sides;
};

// theta n_hat for the edge (a, b): Lambert's edge term, its angle by atan2 (accurate near 0 and
// pi, where acos is not).
glm::vec3 ltcEdge(glm::vec3 a, glm::vec3 b) {
  a = glm::normalize(a), b = glm::normalize(b);
  const glm::vec3 c = glm::cross(a, b);
  const float s = glm::length(c);
  return s > 1e-7f ? c * (std::atan2(s, glm::dot(a, b)) / s) : glm::vec3(0.0f);
}

// Vertex k of the light's polygon relative to p, mapped by toLocal: counter-clockwise seen from the
// lit side, reversed when p sees a two-sided light's back. A disc: the regular `count`-gon of its area.
glm::vec3 ltcVertex(const Light& L, int k, int count, bool reversed, glm::vec3 p, const glm::mat3& toLocal) {
  const int i = reversed ? count - 1 - k : k;
  glm::vec3 q;
  if (L.kind == LightKind::Disc) {
    const glm::vec3 m = L.direction;
    const glm::vec3 u = glm::normalize(glm::cross(std::fabs(m.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), m));
    const glm::vec3 v = glm::cross(m, u);
    const float step = 2.0f * kPi / float(count);
    const float r = L.radius * std::sqrt(step / std::sin(step));  // (sides/2) r'^2 sin(step) = pi r^2
    q = L.position + r * (std::cos(step * float(i)) * u + std::sin(step * float(i)) * v) - p;
  } else {
    q = L.vertices[size_t(i)] - p;
  }
  return toLocal * q;
}

// The clamped cosine's form factor of the mapped polygon: clipped to z >= 0 as Sutherland and
// Hodgman (1974) would (each edge's part above, and the horizon segment from where the polygon
// leaves to where it comes back), or unclipped through its vector form factor F taken for a sphere's.
float ltcFormFactor(const Light& L, int count, bool reversed, glm::vec3 p, const glm::mat3& toLocal, Horizon horizon,
                    const Texture2D& sphere) {
  glm::vec3 whole(0.0f), clipped(0.0f), exitAt(0.0f), entryAt(0.0f);
  bool exited = false, entered = false;
  glm::vec3 a = ltcVertex(L, 0, count, reversed, p, toLocal);
  for (int k = 0; k < count; ++k) {
    const glm::vec3 b = ltcVertex(L, k + 1 == count ? 0 : k + 1, count, reversed, p, toLocal);
    if (horizon != Horizon::Clip) {
      whole += ltcEdge(a, b);
    } else if (a.z >= 0.0f && b.z >= 0.0f) {
      clipped += ltcEdge(a, b);
    } else if (a.z >= 0.0f || b.z >= 0.0f) {
      const glm::vec3 x = a + (b - a) * (a.z / (a.z - b.z));
      if (a.z >= 0.0f) {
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
  if (horizon == Horizon::Clip) {
    if (entered && exited) clipped += ltcEdge(exitAt, entryAt);
    return std::max(clipped.z * (-1.0f / (2.0f * kPi)), 0.0f);
  }
  const glm::vec3 f = whole * (-1.0f / (2.0f * kPi));
  const float len = glm::length(f);
  if (!(len > 0.0f)) return 0.0f;
  if (horizon == Horizon::SphereAnalytic) return std::max((len * len + f.z) / (len + 1.0f), 0.0f);
  const float n = float(sphere.width());
  const glm::vec2 uv(f.z / len * 0.5f + 0.5f, std::min(len, 1.0f));
  return len * sphere.bilinear(0, uv * ((n - 1.0f) / n) + 0.5f / n).x;
}

// One light's diffuse (rho/pi) and specular (GGX) radiance per unit emission. In the light's plane
// it is seen edge-on (no solid angle): 0, the limit, as polygon-light-exact's. Taken as its back
// there, a two-sided light in the shading plane would keep every edge (all on the horizon, z = 0)
// and, about a point on it, sum to a whole form factor of 1.
glm::vec3 ltcShadeLight(const Light& L, const Surface& s, const Material& mt, const Tables& tb) {
  const float side = glm::dot(L.direction, s.position - L.position);
  const bool front = side > 0.0f;
  if (!front && !(L.twoSided && side < 0.0f)) return glm::vec3(0.0f);
  const int count = L.kind == LightKind::Disc ? mt.sides : int(L.vertices.size());
  if (count < 3) return glm::vec3(0.0f);
  const glm::vec3 n = s.normal;
  const float nv = std::clamp(glm::dot(n, s.view), 0.0f, 1.0f);
  glm::vec3 t1 = s.view - n * glm::dot(n, s.view);
  t1 = glm::dot(t1, t1) > 1e-12f ? glm::normalize(t1)
                                 : glm::normalize(glm::cross(std::fabs(n.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), n));
  const glm::vec3 t2 = glm::cross(n, t1);
  glm::vec3 dnf;
  const glm::mat3 inv = shadelab::ltc::ltcLookup(*tb.matrix, *tb.amplitude, mt.roughness, nv, dnf);
  const glm::mat3 frame = glm::transpose(glm::mat3(t1, t2, n));  // world -> (t1, t2, n)
  const float diffuse = ltcFormFactor(L, count, !front, s.position, frame, mt.horizon, *tb.sphere);
  const float specular = ltcFormFactor(L, count, !front, s.position, inv * frame, mt.horizon, *tb.sphere);
  return mt.albedo * diffuse + (mt.f0 * (dnf.y - dnf.z) + dnf.z) * specular;
}

Material materialOf(const ParamValues& p) {
  return {p.vec("albedo"), p.vec("f0"), p.vec("ambient_reflectance") * p.vec("ambient_radiance"), p.real("roughness"),
          p.choiceAs<Horizon>("horizon", {{"clip", Horizon::Clip},
                                          {"sphere-table", Horizon::SphereTable},
                                          {"sphere-analytic", Horizon::SphereAnalytic}}),
          p.integer("disc_sides")};
}

// The horizon-clipped form factor of a sphere over its unclipped one, at (cos elevation, unclipped
// form factor sin^2 sigma) = (2 i/(n-1) - 1, j/(n-1)): Snyder's closed form (scene/lights/sphere.h).
Image sphereTable(int n) {
  Image t(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double z = 2.0 * i / (n - 1) - 1.0, len = std::max(double(j) / (n - 1), 1e-6);
      t.at(i, j) = glm::vec3(float(sphereIrradianceExact(len, z) / (conv::kPiD * len)));
    }
  return t;
}

const DomainCase* domain(const ParamValues&, const Light& L, const Surface& s) {
  return lightPlace(L, s.position) == LightPlace::InPlane ? &kInLightPlane : nullptr;
}

}  // namespace

Precomputed precompute(const Environment&, const ParamValues& p) {
  shadelab::ltc::TableTextures tables = shadelab::ltc::loadTableTextures(p);
  const int size = tables.matrix.width();  // the sphere's table at the fitted table's side
  Precomputed pre;
  pre.textures["u_ltcMatrix"] = std::move(tables.matrix);
  pre.textures["u_ltcAmplitude"] = std::move(tables.amplitude);
  pre.textures["u_ltcSphere"] = Texture2D::fromImage(sphereTable(size), Wrap::ClampToEdge, Wrap::ClampToEdge, false);
  return pre;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Material mt = materialOf(in.params);
  const Tables tb{&in.pre.texture("u_ltcMatrix"), &in.pre.texture("u_ltcAmplitude"), &in.pre.texture("u_ltcSphere")};
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::vec3 sum = mt.ambient;
    for (const Light& L : lights) sum += L.emission * ltcShadeLight(L, s, mt, tb);
    return sum;
  };
}

CpuShader reference(const ShadeInputs& in) {
  const Material mt = materialOf(in.params);
  return lambertGgxReference(in, mt.albedo, mt.f0, mt.roughness, mt.ambient);
}

// The row's material and choices.
std::vector<ParamSpec> ltcParams() {
  return concat(
      {ggxAreaMaterialParams(),
       {P::choice("horizon", {"clip", "sphere-table", "sphere-analytic"}, 0,
                  "the polygon clipped to the horizon (exact), or unclipped and its vector form factor taken for a "
                  "sphere's: tabulated from Snyder's form, or three.js's fit max((l^2 + F.z)/(l + 1), 0)")},
       shadelab::ltc::tableParams(),
       {P::integer("disc_sides", 12, 3, 16, "", "a disc light as the regular polygon of its area with this many sides")},
       ambientParams()});
}

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ltc",
      .family = "lighting",
      .question = kAreaSpecularQuestion,
      .summary = "Linearly transformed cosines: GGX specular and Lambert diffuse from rect, polygon and disc lights (the lab's fitted tables)",
      .formula = kFormula,
      .quantity = Quantity::Radiance,
      .params = ltcParams(),
      .precompute = precompute,
      .glsl = "lighting/ltc.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference,
      .environment = EnvironmentUse::never(),
      .lights = LightUse::only({LightKind::Rect, LightKind::Polygon, LightKind::Disc}),
      .domain = domain};
}

}  // namespace shadelab::twin::ltc
