// A tube light (a capsule: the points within radius r of the segment between its ends) of
// constant radiance L: the seed's view at its centre by its projected area, its drawn shape, and
// the reference over its visible part (scene/lights/polar.h about its centre, its visible arc
// along each azimuth in closed form). No closed-form irradiance.
// GLSL twin: glsl/scene/lights/tube.glsl.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/conventions.h"
#include "scene/lights/polar.h"

namespace shadelab {

// The segment's point nearest the origin, t = -L0.Ld / |Ld|^2 clamped to [0, 1].
bool insideCapsule(glm::vec3 L0, glm::vec3 Ld, float radius) {
  const float dd = glm::dot(Ld, Ld);
  const glm::vec3 x = L0 + (dd > 0.0f ? std::clamp(-glm::dot(L0, Ld) / dd, 0.0f, 1.0f) : 0.0f) * Ld;
  return glm::dot(x, x) < radius * radius;
}

namespace {
// The unit axis and length of the segment (any unit axis when the ends meet: a sphere).
glm::vec3 tubeAxis(const Light& L, float& length) {
  const glm::vec3 ba = L.vertices.size() == 2 ? L.vertices[1] - L.vertices[0] : glm::vec3(0.0f);
  length = glm::length(ba);
  return length > 0.0f ? ba / length : glm::vec3(0, 1, 0);
}
}  // namespace

// RTR 4th ed. §10.1's E_L = L Omega with the capsule's solid angle seen from afar, its projected
// area over d^2: (pi r^2 + 2 r len sin psi) / d^2, psi between the axis and l; at most pi (a
// surface facing a light that fills its hemisphere).
glm::vec3 tubeCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  float len;
  const glm::vec3 u = tubeAxis(L, len);
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  const float area = conv::kPi * L.radius * L.radius + 2.0f * L.radius * len * glm::length(glm::cross(l, u));
  return L.emission * (d2 > 0.0f ? std::min(area / d2, conv::kPi) : (area > 0.0f ? conv::kPi : 0.0f));
}

// The nearest of the body's and the caps' roots at t > 1e-4 (from inside, the exit).
bool tubeIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) {
  radiance = L.emission;
  t = 0.0f;
  if (L.vertices.size() != 2 || !(L.radius > 0.0f)) return false;
  float len;
  const glm::vec3 u = tubeAxis(L, len), a = L.vertices[0];
  const float r2 = L.radius * L.radius;
  float best = -1.0f;
  const auto take = [&](float root, bool onPiece) {
    if (onPiece && root > 1e-4f && (best < 0.0f || root < best)) best = root;
  };
  // The body: |(ro + t rd - a) - ((ro + t rd - a).u) u|^2 = r^2 with 0 <= (.).u <= len.
  const glm::vec3 oa = ro - a;
  const float y0 = glm::dot(oa, u), yd = glm::dot(rd, u);
  const glm::vec3 op = oa - y0 * u, dp = rd - yd * u;
  const float A = glm::dot(dp, dp), B = glm::dot(op, dp), C = glm::dot(op, op) - r2;
  if (A > 1e-12f && B * B - A * C >= 0.0f) {
    const float s = std::sqrt(B * B - A * C);
    for (float root : {(-B - s) / A, (-B + s) / A}) {
      const float y = y0 + root * yd;
      take(root, y >= 0.0f && y <= len);
    }
  }
  // The caps: the half of the sphere at each end that lies beyond the segment.
  for (int end = 0; end < 2; ++end) {
    const glm::vec3 oc = ro - L.vertices[size_t(end)];
    const float b = glm::dot(oc, rd), h = b * b - (glm::dot(oc, oc) - r2);
    if (h < 0.0f) continue;
    for (float root : {-b - std::sqrt(h), -b + std::sqrt(h)}) {
      const float y = glm::dot(oc + root * rd, u);
      take(root, end == 0 ? y <= 0.0f : y >= 0.0f);
    }
  }
  t = best;
  return best > 0.0f;
}

namespace {
void tubeDerive(Light& L) {
  if (L.vertices.size() != 2) return;
  L.position = 0.5f * (L.vertices[0] + L.vertices[1]);
  float len;
  L.direction = tubeAxis(L, len);
}

// About the direction to its centre (or the normal, when that is below the horizon), graded
// from its angular radius; the rule's size sets the quality (kReferenceOrder per piece at 1).
glm::dvec3 tubeIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                         const void* ctx) {
  if (!(L.radius > 0.0f)) return glm::dvec3(0.0);  // a segment: no surface, no light (lightHasNoSize)
  const glm::dvec3 toC = glm::dvec3(L.position) - p;
  const double d = glm::length(toC);
  const double reach = double(L.radius) + (L.vertices.size() == 2 ? 0.5 * glm::length(glm::dvec3(L.vertices[1] - L.vertices[0])) : 0.0);
  const double width = d > reach ? std::asin(reach / d) : 0.5 * conv::kPiD;
  const int quality = std::max(1, int(rule.x.size()) / kReferenceOrder);
  return integrateAbout(L, p, n, d > 0.0 ? toC / d : n, width, quality, f, ctx);
}


// The ends of LightKindSpec::arc for the capsule. In the plane through p spanned by r and e the capsule's
// section is the union of its end spheres' discs and the finite body's section (an ellipse cut
// by the slab between the ends); that union is convex, so its angular extent from p is the hull
// of the discs' extents and of the directions tangent to the body's ellipse at points inside the
// slab (the body's section's other extremes, its corners, lie in the discs). A ray w from p
// touches the infinite body where (o.w')^2 = |w'|^2 (|o|^2 - r^2), w' and o the parts of w and
// p - a across the axis: a quadratic form in (cos rho, sin rho), four roots on the circle.
// The first and last end in turn as directions (x, y) = (cos rho, sin rho) about r, unnormalised.
enum class ArcEnds { None, Inside, Found };
ArcEnds tubeArcEnds(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& x0, double& y0, double& x1, double& y1) {
  const double R = L.radius;
  if (L.vertices.size() != 2 || !(R > 0.0)) return ArcEnds::None;
  const glm::dvec3 a(L.vertices[0]), b(L.vertices[1]);
  const glm::dvec3 ba = b - a;
  const double len = glm::length(ba);
  const glm::dvec3 u = len > 0.0 ? ba / len : glm::dvec3(0, 1, 0);
  const glm::dvec3 pa = p - a;
  const double y0p = glm::dot(pa, u);
  {  // inside: every direction
    const glm::dvec3 x = pa - std::clamp(y0p, 0.0, len) * u;
    if (glm::dot(x, x) <= R * R) return ArcEnds::Inside;
  }
  // Candidate ends, as directions (x, y) = (cos rho, sin rho) about r, unnormalised; every one is
  // seen. In directions rather than angles: no sine or cosine.
  double ex[6], ey[6];
  int count = 0;
  const glm::dvec3 m = glm::cross(r, e);
  for (const glm::dvec3& c : {a, b}) {
    // The end sphere's section, a disc of radius^2 rad2 at (cx, cy): its tangents, (cx, cy) turned by
    // +-asin(sqrt(rad2 / d2)), each scaled by sqrt(d2).
    const glm::dvec3 q = c - p;
    const double h = glm::dot(m, q), cx = glm::dot(r, q), cy = glm::dot(e, q);
    const double rad2 = R * R - h * h, d2 = cx * cx + cy * cy;
    if (!(rad2 > 0.0) || !(d2 > rad2)) continue;
    const double co = std::sqrt(d2 - rad2), si = std::sqrt(rad2);
    ex[count] = cx * co + cy * si, ey[count++] = cy * co - cx * si;
    ex[count] = cx * co - cy * si, ey[count++] = cy * co + cx * si;
  }
  const glm::dvec3 o = pa - y0p * u, rp = r - glm::dot(r, u) * u, ep = e - glm::dot(e, u) * u;
  const double K = glm::dot(o, o) - R * R;
  if (K > 0.0) {
    const double al = glm::dot(o, rp), be = glm::dot(o, ep);
    const double A = al * al - K * glm::dot(rp, rp), B = al * be - K * glm::dot(rp, ep), C = be * be - K * glm::dot(ep, ep);
    const double P = 0.5 * (A + C), Qc = 0.5 * (A - C), Qm = std::sqrt(Qc * Qc + B * B);
    if (Qm > 0.0 && std::abs(P) <= Qm) {
      // The roots 2 rho = psi +- gamma, psi = atan2(B, Qc), cos(gamma) = -P / Qm: cos and sin of
      // 2 rho by the angle sum, then of rho (either of rho and rho + pi) by the half angle.
      const double cg = std::clamp(-P / Qm, -1.0, 1.0), sg = std::sqrt(std::max(1.0 - cg * cg, 0.0));
      const double cpsi = Qc / Qm, spsi = B / Qm;
      for (double sign : {1.0, -1.0}) {
        const double c2 = std::clamp(cpsi * cg - sign * spsi * sg, -1.0, 1.0), s2 = spsi * cg + sign * cpsi * sg;
        // rho and rho + pi: one on the front nappe (o.w' < 0), the other on the back, unless on the axis.
        double cr = std::sqrt(0.5 * (1.0 + c2)), sr = std::copysign(std::sqrt(0.5 * (1.0 - c2)), s2);
        const glm::dvec3 wp = cr * rp + sr * ep;
        const double ww = glm::dot(wp, wp);
        double ow = glm::dot(o, wp);
        if (!(ww > 1e-24)) continue;  // along the axis: never touched
        if (!(ow < 0.0)) cr = -cr, sr = -sr, ow = -ow;
        if (!(ow < 0.0)) continue;
        const double y = y0p + (-ow / ww) * glm::dot(cr * r + sr * e, u);
        if (y >= 0.0 && y <= len) ex[count] = cr, ey[count++] = sr;
      }
    }
  }
  if (count == 0) return ArcEnds::None;
  // The extent is less than pi (p outside a convex body), so that the sign of a cross product
  // orders any two ends: the first and last in turn.
  int lo = 0, hi = 0;
  for (int i = 1; i < count; ++i) {
    if (ex[lo] * ey[i] - ey[lo] * ex[i] < 0.0) lo = i;
    if (ex[hi] * ey[i] - ey[hi] * ex[i] > 0.0) hi = i;
  }
  x0 = ex[lo], y0 = ey[lo], x1 = ex[hi], y1 = ey[hi];
  return ArcEnds::Found;
}

// LightKindSpec::arc: the ends' angles, the first in (-pi, pi], cut to [0, pi].
bool tubeArc(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1) {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  const ArcEnds ends = tubeArcEnds(L, p, r, e, x0, y0, x1, y1);
  if (ends == ArcEnds::None) return false;
  if (ends == ArcEnds::Inside) {
    rho0 = 0.0, rho1 = conv::kPiD;
    return true;
  }
  const double first = std::atan2(y0, x0);
  const double last = first + std::atan2(x0 * y1 - y0 * x1, x0 * x1 + y0 * y1);
  for (double shift : {-2.0 * conv::kPiD, 0.0, 2.0 * conv::kPiD}) {
    rho0 = std::max(first + shift, 0.0), rho1 = std::min(last + shift, conv::kPiD);
    if (rho1 > rho0) return true;
  }
  return false;
}

// LightKindSpec::arcHalfTan: the same interval as t = tan(rho / 2), from the ends' directions
// without an angle: tan(theta / 2) of (x, y) at theta in (-pi, pi] is y / (|(x, y)| + x), or
// (|(x, y)| - x) / y where x < 0 (neither cancels). The last end lies past pi (t = infinity) where
// the turn from the first crosses the negative x axis: the first at y >= 0, the last below it.
bool tubeArcHalfTan(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& t0, double& t1) {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  const ArcEnds ends = tubeArcEnds(L, p, r, e, x0, y0, x1, y1);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (ends == ArcEnds::None) return false;
  if (ends == ArcEnds::Inside) {
    t0 = 0.0, t1 = kInf;
    return true;
  }
  const auto halfTan = [](double x, double y) {
    const double l = std::sqrt(x * x + y * y);
    return x >= 0.0 ? y / (l + x) : (l - x) / y;
  };
  const bool pastPi = !std::signbit(y0) && (y1 < 0.0 || (y1 == 0.0 && x1 < 0.0));  // a first end at -0: theta = -pi, as atan2
  t0 = std::max(halfTan(x0, y0), 0.0);
  t1 = pastPi ? kInf : halfTan(x1, y1);
  return t1 > t0;
}
}  // namespace

namespace {
LightPlace tubePlace(const Light& L, glm::vec3 p) {
  return L.vertices.size() == 2 && insideCapsule(L.vertices[0] - p, L.vertices[1] - L.vertices[0], L.radius) ? LightPlace::Inside
                                                                                                             : LightPlace::Apart;
}
// The benchmarks' tube: the example's size (1.2 m long, radius 0.08 m: a fluorescent tube)
// across the line to `facing`, level, or tilted by `tilt` out of the level.
Light tubeBuild(glm::vec3 centre, glm::vec3 facing, float tilt) {
  const glm::vec3 n = glm::normalize(facing - centre), across = levelAcross(n);
  const glm::vec3 axis = std::cos(tilt) * across + std::sin(tilt) * glm::normalize(glm::cross(n, across));
  Light L;
  L.position = centre;
  L.radius = 0.08f;
  L.vertices = {centre - 0.6f * axis, centre + 0.6f * axis};
  return L;
}
}  // namespace

namespace light_kinds {
const LightKindSpec& tube() {
  static const LightKindSpec k{
      .kind = LightKind::Tube,
      .name = "tube",
      .summary = "a tube (capsule: a segment's points within its radius) of constant radiance L",
      .sides = "emits to every side",
      .strength = {"radiance", "W/(m^2 sr)", "L, constant over the surface"},
      .params = {LightParam::points("ends", 2, 2, "the segment's two ends (equal ends: a sphere)"),
                 LightParam::length("radius", &Light::radius, 0, 1e3, "its radius (0: no light)")},
      .example = {.kind = LightKind::Tube,
                  .position = {0.0f, 1.8f, 0.8f},
                  .direction = {1, 0, 0},
                  .radius = 0.08f,
                  .emission = glm::vec3(6.0f),
                  .vertices = {{-0.6f, 1.8f, 0.8f}, {0.6f, 1.8f, 0.8f}}},
      .glsl = "scene/lights/tube.glsl",
      .glslPrefix = "tube",
      .derive = tubeDerive,
      .centreIrradiance = tubeCentreIrradiance,
      .intersect = tubeIntersect,
      .integrate = tubeIntegrate,
      .arc = tubeArc,
      .arcHalfTan = tubeArcHalfTan,
      .place = tubePlace,
      .build = tubeBuild,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
