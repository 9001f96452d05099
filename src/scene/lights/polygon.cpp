// A convex polygon light of constant radiance L, lit on the side (v1 - v0) x (v2 - v0) points to
// (counter-clockwise seen from there) or on both sides: the seed's view of it as a disc of its
// area at its centre, the exact horizon-clipped irradiance (Lambert's edge formula), and the
// reference over its area above the horizon. GLSL twin: glsl/scene/lights/polygon.glsl.
#include "scene/lights/polygon.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "scene/lights/quadrature.h"

namespace shadelab {
using conv::kPiD;

namespace {
std::vector<glm::dvec3> verticesOf(const Light& L) { return {L.vertices.begin(), L.vertices.end()}; }

// Twice the vector area of the polygon (Newell): its length is twice the area, its direction the normal.
glm::dvec3 vectorArea2(const std::vector<glm::dvec3>& v) {
  glm::dvec3 a(0.0);
  for (size_t i = 0; i < v.size(); ++i) a += glm::cross(v[i], v[(i + 1) % v.size()]);
  return a;
}
}  // namespace

std::vector<glm::dvec3> clipToHorizon(const std::vector<glm::dvec3>& polygon, glm::dvec3 p, glm::dvec3 n) {
  std::vector<glm::dvec3> out;
  const size_t m = polygon.size();
  for (size_t i = 0; i < m; ++i) {
    const glm::dvec3 a = polygon[i], b = polygon[(i + 1) % m];
    const double da = glm::dot(n, a - p), db = glm::dot(n, b - p);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));  // the edge crosses the plane
  }
  return out;
}

double polygonIrradiance(const std::vector<glm::dvec3>& vertices, glm::dvec3 p, glm::dvec3 n) {
  const std::vector<glm::dvec3> clipped = clipToHorizon(vertices, p, n);
  if (clipped.size() < 3) return 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < clipped.size(); ++i) {
    const glm::dvec3 a = glm::normalize(clipped[i] - p), b = glm::normalize(clipped[(i + 1) % clipped.size()] - p);
    const glm::dvec3 c = glm::cross(a, b);
    const double s = glm::length(c);
    if (s > 0.0) sum += std::atan2(s, glm::dot(a, b)) * glm::dot(n, c) / s;
  }
  return 0.5 * std::abs(sum);
}

double polygonLightIrradiance(const Light& L, glm::dvec3 p, glm::dvec3 n) {
  const double side = glm::dot(glm::dvec3(L.direction), p - glm::dvec3(L.position));
  if (!(side > 0.0) && !(L.twoSided && side < 0.0)) return 0.0;
  return polygonIrradiance(verticesOf(L), p, n);
}

void derivePolygonGeometry(Light& L) {
  if (L.vertices.size() < 3) return;
  const std::vector<glm::dvec3> v = verticesOf(L);
  const glm::dvec3 a2 = vectorArea2(v);
  const double area = 0.5 * glm::length(a2);
  // Area centroid: the fan's triangles' centroids weighted by their signed areas.
  glm::dvec3 c(0.0);
  double w = 0.0;
  for (size_t i = 1; i + 1 < v.size(); ++i) {
    const double t = glm::dot(glm::cross(v[i] - v[0], v[i + 1] - v[0]), a2);
    c += t * (v[0] + v[i] + v[i + 1]) / 3.0;
    w += t;
  }
  L.position = w != 0.0 ? glm::vec3(c / w) : glm::vec3(v[0]);
  const glm::dvec3 m = glm::cross(v[1] - v[0], v[2] - v[0]);
  if (glm::length(m) > 0.0) L.direction = glm::vec3(glm::normalize(m));
  L.radius = float(std::sqrt(area / kPiD));
}

// As a disc of the polygon's area at its centre (Frostbite 2014 §4.7.2's facing form, r^2 = A/pi):
// E_L = pi L r^2/(r^2 + d^2) max(m.(-l), 0), |m.l| when two-sided.
glm::vec3 polygonCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  const float r2 = L.radius * L.radius, facing = glm::dot(L.direction, -l);
  return r2 > 0.0f ? conv::kPi * L.emission * (r2 / (r2 + d2)) * (L.twoSided ? std::abs(facing) : std::max(facing, 0.0f))
                   : glm::vec3(0.0f);
}

bool polygonIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) {
  const glm::vec3 m = glm::normalize(L.direction);  // as the renderer uploads it
  const float dn = glm::dot(rd, m);
  t = 0.0f;
  radiance = dn > 0.0f && !L.twoSided ? glm::vec3(0.0f) : L.emission;  // an unlit back is black
  if (!(std::abs(dn) > 1e-8f)) return false;
  t = glm::dot(L.position - ro, m) / dn;
  if (!(t > 1e-4f)) return false;
  const glm::vec3 q = ro + t * rd;
  // Inside a convex polygon: on the inner side of every edge (counter-clockwise about m).
  const size_t k = L.vertices.size();
  for (size_t i = 0; i < k; ++i)
    if (glm::dot(glm::cross(L.vertices[(i + 1) % k] - L.vertices[i], q - L.vertices[i]), m) < 0.0f) return false;
  return k >= 3;
}

// Over the visible part's area (the polygon clipped to the horizon), d omega = h / |x - p|^3 dA
// with h the distance from p to the light's plane. The integrand is steep within about
// |p - q| of q, the point of the polygon nearest the foot of p on the plane: a fan of triangles
// from q (all of positive area: q is inside or on the boundary of the convex polygon), each in
// Duffy coordinates from q, u graded geometrically from |p - q|.
glm::dvec3 polygonIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                            const void* ctx) {
  if (L.vertices.size() < 3) return glm::dvec3(0.0);
  const glm::dvec3 m = glm::normalize(glm::dvec3(L.direction)), c(L.position);
  const double side = glm::dot(m, p - c), h = std::abs(side);
  if (!(side > 0.0) && !(L.twoSided && side < 0.0)) return glm::dvec3(0.0);
  const std::vector<glm::dvec3> poly = clipToHorizon(verticesOf(L), p, n);
  const size_t k = poly.size();
  if (k < 3) return glm::dvec3(0.0);
  // The foot of p, or the nearest point of the boundary when the foot is outside.
  glm::dvec3 q = p - side * m;
  bool inside = true;
  double nearest = 1e300;
  glm::dvec3 onEdge = q;
  for (size_t i = 0; i < k; ++i) {
    const glm::dvec3 a = poly[i], e = poly[(i + 1) % k] - a;
    if (glm::dot(glm::cross(e, q - a), m) < 0.0) inside = false;
    const double t = std::clamp(glm::dot(q - a, e) / std::max(glm::dot(e, e), 1e-300), 0.0, 1.0);
    const glm::dvec3 x = a + t * e;
    if (glm::length(x - q) < nearest) nearest = glm::length(x - q), onEdge = x;
  }
  if (!inside) q = onEdge;
  double reach = 0.0;
  for (const glm::dvec3& v : poly) reach = std::max(reach, glm::length(v - q));
  const double g = glm::length(p - q) / std::max(reach, 1e-300);
  glm::dvec3 acc(0.0);
  for (size_t i = 0; i < k; ++i) {
    const glm::dvec3 a = poly[i] - q, b = poly[(i + 1) % k] - q;
    const double area2 = glm::dot(glm::cross(a, b), m);  // twice the triangle's area, >= 0
    if (!(area2 > 0.0)) continue;  // the edges through q
    // x(u, s) = q + u (a + s (b - a)), dA = u |a x b| du ds, u and s in [0, 1]. Along s the
    // integrand peaks where the segment passes nearest p (an edge close to the foot of p, as
    // the horizon clip makes): s is graded about that point by p's distance to it.
    const glm::dvec3 e = b - a, foot = p - side * m - q;
    const double e2 = glm::dot(e, e);
    glm::dvec3 tri(0.0);
    light_quadrature::piecewise(0.0, 1.0, light_quadrature::gradedBreaks(0.0, g, 0.0, 1.0, false), rule, [&](double u) {
      const double s0 = std::clamp(glm::dot(foot / u - a, e) / e2, 0.0, 1.0);
      const double ws = std::sqrt(h * h + glm::dot(foot - u * (a + s0 * e), foot - u * (a + s0 * e))) / (u * std::sqrt(e2));
      glm::dvec3 line(0.0);
      light_quadrature::piecewise(0.0, 1.0, light_quadrature::gradedBreaks(s0, ws, 0.0, 1.0, true), rule,
                                  [&](double s) {
                                    const glm::dvec3 v = q + u * (a + s * e) - p;
                                    const double len = glm::length(v);
                                    return f(v / len, ctx) * (h / (len * len * len));
                                  }, line);
      return line * u;
    }, tri);
    acc += tri * area2;
  }
  return acc;
}

namespace {
double polygonExact(const Light& L, glm::dvec3 p, glm::dvec3 n) { return polygonLightIrradiance(L, p, n); }

// Coplanar, convex and not degenerate: every vertex within 1e-4 of the size from the plane of
// the first three, every turn the same way about the normal, no edge or turn of zero length.
std::string polygonCheck(const Light& L) {
  const std::vector<glm::dvec3> v = verticesOf(L);
  const size_t k = v.size();
  double size = 0.0;
  for (const glm::dvec3& x : v) size = std::max(size, glm::length(x - v[0]));
  if (!(size > 0.0)) return "its vertices are all one point";
  const glm::dvec3 m = glm::cross(v[1] - v[0], v[2] - v[0]);
  if (!(glm::length(m) > 1e-6 * size * size)) return "its first three vertices are in a line (degenerate)";
  const glm::dvec3 u = glm::normalize(m);
  for (size_t i = 0; i < k; ++i) {
    if (std::abs(glm::dot(u, v[i] - v[0])) > 1e-4 * size)
      return "vertex " + std::to_string(i) + " is off the plane of the first three (not planar)";
    if (!(glm::length(v[(i + 1) % k] - v[i]) > 1e-6 * size)) return "vertices " + std::to_string(i) + " and " +
                                                                    std::to_string((i + 1) % k) + " coincide (degenerate)";
  }
  double turned = 0.0;
  for (size_t i = 0; i < k; ++i) {
    const glm::dvec3 e0 = v[(i + 1) % k] - v[i], e1 = v[(i + 2) % k] - v[(i + 1) % k];
    const double turn = glm::dot(glm::cross(e0, e1), u);
    if (!(turn > 1e-6 * size * size))
      return "it turns the other way (or not at all) at vertex " + std::to_string((i + 1) % k) +
             ": the vertices must go counter-clockwise round a convex polygon, seen from its lit side";
    turned += std::atan2(turn, glm::dot(e0, e1));
  }
  if (std::abs(turned - 2.0 * kPiD) > 1e-6) return "its edges wind round more than once (not convex)";
  return "";
}
}  // namespace

// The polygon's cone of directions from p is the intersection of the half-spaces s_k m_k . u >= 0
// of its edges' planes through p (m_k = (v_k - p) x (v_k+1 - p), s_k its sign at the centroid).
// Along u(rho) = cos(rho) r + sin(rho) e each is a half-circle rho in [c_k - pi/2, c_k + pi/2]
// (mod 2 pi), so within [0, pi] an interval; the cone's arc is their intersection.
bool polygonArc(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1) {
  const size_t k = L.vertices.size();
  if (k < 3) return false;
  const glm::dvec3 m = glm::normalize(glm::dvec3(L.direction)), c(L.position);
  const double side = glm::dot(m, p - c);
  if (!(side > 0.0) && !(L.twoSided && side < 0.0)) return false;  // the unlit back, or in its plane
  rho0 = 0.0, rho1 = conv::kPiD;
  for (size_t i = 0; i < k; ++i) {
    const glm::dvec3 a = glm::dvec3(L.vertices[i]) - p, b = glm::dvec3(L.vertices[(i + 1) % k]) - p;
    glm::dvec3 plane = glm::cross(a, b);
    if (glm::dot(plane, c - p) < 0.0) plane = -plane;
    const double A = glm::dot(plane, r), B = glm::dot(plane, e);
    if (A == 0.0 && B == 0.0) continue;  // the circle lies in this edge's plane
    const double centre = std::atan2(B, A);
    // The half-circle's part in [0, pi]: one of its copies centre + 2 pi j meets it.
    double lo = 1.0, hi = 0.0;
    for (double cc : {centre - 2.0 * conv::kPiD, centre, centre + 2.0 * conv::kPiD}) {
      const double a0 = std::max(cc - 0.5 * conv::kPiD, 0.0), a1 = std::min(cc + 0.5 * conv::kPiD, conv::kPiD);
      if (a1 > a0 && a1 - a0 > hi - lo) lo = a0, hi = a1;
    }
    if (!(hi > lo)) return false;
    rho0 = std::max(rho0, lo), rho1 = std::min(rho1, hi);
    if (!(rho1 > rho0)) return false;
  }
  return true;
}

namespace light_kinds {
const LightKindSpec& polygon() {
  static const LightKindSpec k{
      .kind = LightKind::Polygon,
      .name = "polygon",
      .summary = "a convex polygon of constant radiance L, lit on the side (v1 - v0) x (v2 - v0) points to",
      .strength = {"radiance", "W/(m^2 sr)", "L, constant over the lit side"},
      .params = {LightParam::points("vertices", 3, kMaxLightVertices,
                                    "3 to 8 coplanar vertices of a convex polygon, counter-clockwise seen from the lit side"),
                 LightParam::flagParam("two_sided", &Light::twoSided, "lit on both sides")},
      .derived = {LightParam::direction("normal", &Light::direction, "the lit side's normal, along (v1 - v0) x (v2 - v0)")},
      .example = {.kind = LightKind::Polygon,
                  .emission = glm::vec3(5.0f),
                  .vertices = {{1.1f, 2.0f, -0.3f}, {1.5f, 2.0f, 0.4f}, {0.9f, 2.0f, 1.0f}, {0.4f, 2.0f, 0.3f}}},
      .glsl = "scene/lights/polygon.glsl",
      .glslPrefix = "polygon",
      .derive = derivePolygonGeometry,
      .check = polygonCheck,
      .centreIrradiance = polygonCentreIrradiance,
      .exactIrradiance = polygonExact,
      .intersect = polygonIntersect,
      .integrate = polygonIntegrate,
      .arc = polygonArc,
      .place = planarLightPlace,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
