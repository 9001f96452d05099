// Polar quadrature about a direction over any drawn light's visible part (polar.h).
#include "scene/lights/polar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/conventions.h"

namespace shadelab {
namespace {
using conv::kPiD;

// Nodes per radial piece, azimuths, and marching steps per azimuth, at quality 1.
constexpr int kRadialNodes = 12, kMarchSteps = 24, kBisections = 34;
// Adaptive azimuths: each piece's Gauss-Kronrod error estimate, relative to the whole, at quality 1
// (quality q asks for 1/q^2 of it); above the float drawn shape's noise (~1e-7). Pieces stop at
// 1/1024 of the range.
constexpr double kAzimuthTolerance = 1e-5;
// The fast rule's radial pieces ending below this (rad) are integrated in tan(rho / 2): there
// d(tan(rho / 2)) / d rho = (1 + tan^2) / 2 lies in [1/2, 2], as smooth as rho itself.
constexpr double kTanLimit = 2.0 * conv::kPiD / 3.0;
// Gauss-Kronrod (7, 15) on [-1, 1]: the Kronrod nodes and weights, x[7] = 0, and Gauss's
// weights at x[1], x[3], x[5], x[7].
constexpr double kKronrodX[8] = {0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                                 0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                                 0.207784955007898468, 0.0};
constexpr double kKronrodW[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                 0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                 0.204432940075298892, 0.209482141084727828};
constexpr double kGaussW[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945, 0.417959183673469388};

glm::dvec3 perpendicularTo(glm::dvec3 a) {
  const glm::dvec3 h = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(a, h));
}

double angleBetween(glm::dvec3 a, glm::dvec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

// Whether direction w from p reaches L's lit side above the horizon of n (its drawn shape, at
// unit emission, so that a one-sided light's back, drawn black, does not count). The ray starts
// at the light's bounding sphere, start = p + s0 w with s0 = d - 1.5 R (no part of the light is
// nearer), so that the float shape's quadratic does not cancel (r^2 against d^2) far from a small light.
struct Visibility {
  const LightKindSpec& spec;
  Light unit;
  glm::dvec3 p, n;
  double s0;
  bool operator()(glm::dvec3 w) const {
    if (!(glm::dot(n, w) > 0.0)) return false;
    float t;
    glm::vec3 radiance;
    return spec.intersect(unit, glm::vec3(p + s0 * w), glm::vec3(w), t, radiance) && radiance.x > 0.0f;
  }
};
// The azimuths about r (w = cos(rho) r + sin(rho) (cos(phi) e1 + sin(phi) e2)) where the
// visible interval along the great circle turns or closes, in closed form:
// - through a polygon's corners;
// - through the points where the light's outline meets the horizon: the ends of its arc along
//   the horizon's own great circle;
// - where the great circle's plane (through p and r, normal m = cos(psi) e1 + sin(psi) e2, at
//   phi = psi - pi/2) touches a sphere, a tube's end or a disc's rim: there the interval's
//   length has a square-root end. Seen from p a plane at m touches the sphere of centre c and
//   radius R where m.(c - p) = R (m and -m: the same plane); the disc's rim (normal k) where (m.(c - p))^2 =
//   R^2 (1 - (m.k)^2), a quadratic form in (cos psi, sin psi). Each at its point of contact;
// - through a tube's outline's joins (below).
std::vector<double> kinkAzimuths(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 e1, glm::dvec3 e2) {
  const LightKindSpec& spec = lightKindSpec(L.kind);
  std::vector<double> out;
  const auto azimuthOf = [&](glm::dvec3 w) { return std::atan2(glm::dot(w, e2), glm::dot(w, e1)); };
  const auto normalAt = [&](double psi) { return std::cos(psi) * e1 + std::sin(psi) * e2; };
  if (L.kind == LightKind::Polygon || L.kind == LightKind::Rect)
    for (const glm::vec3& v : L.vertices) out.push_back(azimuthOf(glm::dvec3(v) - p));
  {
    const glm::dvec3 h1 = perpendicularTo(n), h2 = glm::cross(n, h1);
    for (double sign : {1.0, -1.0}) {
      double a0 = 0.0, a1 = 0.0;
      if (spec.arc(L, p, sign * h1, sign * h2, a0, a1))
        for (double a : {a0, a1}) out.push_back(azimuthOf(sign * (std::cos(a) * h1 + std::sin(a) * h2)));
    }
  }
  const double R = L.radius;
  // A sphere at c: the planes m.(c - p) = R, touching at c - R m; a tube's end sphere only
  // where the plane also leaves its other end on that side (else it cuts the tube: no end there).
  const auto sphereTangents = [&](glm::dvec3 c, const glm::dvec3* other) {
    const glm::dvec3 q = c - p;
    const double A = glm::dot(q, e1), B = glm::dot(q, e2), M = std::sqrt(A * A + B * B);
    if (!(M > R)) return;
    for (double t : {1.0, -1.0}) {
      const glm::dvec3 m = normalAt(std::atan2(B, A) + t * std::acos(R / M));
      if (other && glm::dot(m, *other - p) < R) continue;
      out.push_back(azimuthOf(q - R * m));
    }
  };
  if (L.kind == LightKind::Sphere) sphereTangents(glm::dvec3(L.position), nullptr);
  if (L.kind == LightKind::Tube && L.vertices.size() == 2) {
    const glm::dvec3 a(L.vertices[0]), b(L.vertices[1]);
    sphereTangents(a, &b);
    sphereTangents(b, &a);
    // Its outline's joins, where the body's straight sides meet the caps' circles (its curvature
    // jumps): the planes through p along the axis u touching the body, m.(a - p) = R with m
    // across u, touch it along a - R m + y u, y from 0 to |b - a|.
    const double len = glm::length(b - a);
    const glm::dvec3 u = len > 0.0 ? (b - a) / len : glm::dvec3(0, 1, 0), pa = p - a, o = pa - glm::dot(pa, u) * u;
    const double ol = glm::length(o);
    if (len > 0.0 && ol > R) {
      const glm::dvec3 f1 = -o / ol, f2 = glm::cross(u, f1);
      for (double t : {1.0, -1.0}) {
        const double chi = t * std::acos(R / ol);
        const glm::dvec3 m = std::cos(chi) * f1 + std::sin(chi) * f2;
        for (const glm::dvec3& end : {a, b}) out.push_back(azimuthOf(end - R * m - p));
      }
    }
  }
  if (L.kind == LightKind::Disc) {
    const glm::dvec3 c(L.position), k = glm::normalize(glm::dvec3(L.direction)), q = c - p;
    const double A = glm::dot(q, e1), B = glm::dot(q, e2), C = glm::dot(k, e1), D = glm::dot(k, e2);
    const double a11 = A * A + R * R * C * C - R * R, a22 = B * B + R * R * D * D - R * R, a12 = A * B + R * R * C * D;
    const double P = 0.5 * (a11 + a22), Qc = 0.5 * (a11 - a22), K = std::sqrt(Qc * Qc + a12 * a12);
    if (K > 0.0 && std::abs(P) <= K) {
      const double theta = std::atan2(a12, Qc), gamma = std::acos(std::clamp(-P / K, -1.0, 1.0));
      for (double twice : {theta + gamma, theta - gamma}) {
        const glm::dvec3 m = normalAt(0.5 * twice);
        const glm::dvec3 across = m - glm::dot(m, k) * k;  // towards the rim point nearest the plane
        const double len = glm::length(across);
        if (!(len > 0.0)) continue;
        const double s = glm::dot(m, q) >= 0.0 ? 1.0 : -1.0;
        out.push_back(azimuthOf(q - s * R * across / len));
      }
    }
  }
  return out;
}
}  // namespace

glm::dvec3 integrateAboutSlow(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                              LightIntegrand f, const void* ctx) {
  const LightKindSpec& spec = lightKindSpec(L.kind);
  // The tube as it was before its arc had a closed form: marched, an independent check of tubeArc.
  const auto arcOf = L.kind == LightKind::Tube ? nullptr : spec.arc;
  const int q = std::max(quality, 1);
  if (!spec.intersect) return spec.integrate(L, p, n, GaussLegendre(kReferenceOrder * q), f, ctx);  // a delta light
  if (lightHasNoSize(L)) return glm::dvec3(0.0);
  Light unit = L;
  unit.emission = glm::vec3(1.0f);
  const glm::dvec3 r = glm::dot(n, axis) > 1e-9 ? glm::normalize(axis) : n;
  const glm::dvec3 e1 = perpendicularTo(r), e2 = glm::cross(r, e1);
  width = std::clamp(width, 1e-9, kPiD);

  // The light's bounding sphere (its centre, plus its radius and farthest vertex) as a cone seen from p.
  const glm::dvec3 c(L.position);
  double R = L.radius;
  for (const glm::vec3& v : L.vertices) R = std::max(R, double(L.radius) + glm::length(glm::dvec3(v) - c));
  const glm::dvec3 toC = c - p;
  const double d = glm::length(toC);
  const Visibility visible{spec, unit, p, n, std::max(d - 1.5 * R, 0.0)};
  const bool tubeAxis = L.kind == LightKind::Tube && L.vertices.size() == 2;
  double rhoLo = 0.0, rhoHi = kPiD, phiMid = 0.0, phiHalf = kPiD;
  bool periodic = true;
  if (d > R * (1.0 + 1e-9)) {
    const double beta = std::asin(R / d), gamma = angleBetween(r, toC / d);
    rhoLo = std::max(gamma - beta, 0.0);
    rhoHi = std::min(gamma + beta, kPiD);
    if (gamma > beta && gamma + beta < kPiD) {  // r outside the cone: only its azimuths
      periodic = false;
      const glm::dvec3 a = toC / d;
      phiMid = std::atan2(glm::dot(a, e2), glm::dot(a, e1));
      phiHalf = std::asin(std::min(std::sin(beta) / std::sin(gamma), 1.0));
    }
  }

  const GaussLegendre radial(kRadialNodes * q);
  const int steps = kMarchSteps * q;
  // The integral along one azimuth: the visible interval of rho, then the graded pieces.
  const auto alongAzimuth = [&](double phi) {
    const glm::dvec3 e = std::cos(phi) * e1 + std::sin(phi) * e2;
    const auto at = [&](double rho) { return std::cos(rho) * r + std::sin(rho) * e; };
    // The horizon along this great circle: n.w = A cos(rho) + B sin(rho) > 0 for rho < atan2(A, -B).
    const double hi = std::min(rhoHi, std::atan2(glm::dot(n, r), -glm::dot(n, e)));
    glm::dvec3 ray(0.0);
    if (!(hi > rhoLo)) return ray;
    // Radial pieces graded from r: [0, w], [w, 2w], [2w, 4w], ... cut to [rho0, rho1].
    const auto radialPieces = [&](double rho0, double rho1) {
      double a = rho0;
      for (double cut = width; a < rho1; cut *= 2.0) {
        if (cut <= a) continue;
        const double b = std::min(cut, rho1), half = 0.5 * (b - a), mid = 0.5 * (b + a);
        for (size_t i = 0; i < radial.x.size(); ++i) {
          const double rho = mid + half * radial.x[i];
          ray += f(at(rho), ctx) * (std::sin(rho) * half * radial.w[i]);
        }
        a = b;
      }
    };
    if (arcOf) {  // the kind's closed-form interval, cut by the cone's range and the horizon
      double a0 = 0.0, a1 = 0.0;
      if (arcOf(unit, p, r, e, a0, a1)) radialPieces(std::max(a0, rhoLo), std::min(a1, hi));
      return ray;
    }
    // March for the first and last sample inside, then bisect each end. Beside the steps, the
    // point of this great circle nearest the light's centre: inside whenever a sphere's chord is
    // not empty, so that a chord thinner than a step near a tangent azimuth is not lost.
    std::vector<double> at0;
    for (int i = 0; i <= steps; ++i) at0.push_back(rhoLo + (hi - rhoLo) * i / steps);
    const auto sampleAt = [&](double rho) {
      if (rho > rhoLo && rho < hi) at0.insert(std::upper_bound(at0.begin(), at0.end(), rho), rho);
    };
    if (d > 0.0) sampleAt(std::atan2(glm::dot(toC, e), glm::dot(toC, r)));
    // A tube, thin beside the steps wherever this circle crosses it obliquely: also where its
    // axis (inside it) crosses the circle's plane, and the points nearest its ends (its caps'
    // centres, as the sphere's above).
    if (tubeAxis) {
      const glm::dvec3 m = glm::cross(r, e), a = glm::dvec3(L.vertices[0]) - p, b = glm::dvec3(L.vertices[1]) - p;
      const double den = glm::dot(m, b - a);
      if (den != 0.0) {
        const double t = -glm::dot(m, a) / den;
        const glm::dvec3 x = a + t * (b - a);
        if (t >= 0.0 && t <= 1.0) sampleAt(std::atan2(glm::dot(x, e), glm::dot(x, r)));
      }
      for (const glm::dvec3& end : {a, b}) sampleAt(std::atan2(glm::dot(end, e), glm::dot(end, r)));
    }
    int first = -1, last = -1;
    for (int i = 0; i < int(at0.size()); ++i) {
      if (visible(at(at0[size_t(i)]))) {
        if (first < 0) first = i;
        last = i;
      }
    }
    if (first < 0) return ray;  // no sample inside: a sliver thinner than a step (its share shrinks with quality)
    const auto edge = [&](double in, double out) {
      for (int k = 0; k < kBisections; ++k) {
        const double mid = 0.5 * (in + out);
        (visible(at(mid)) ? in : out) = mid;
      }
      return 0.5 * (in + out);
    };
    const double rho0 = first == 0 ? rhoLo : edge(at0[size_t(first)], at0[size_t(first - 1)]);
    const double rho1 = last + 1 == int(at0.size()) ? hi : edge(at0[size_t(last)], at0[size_t(last + 1)]);
    radialPieces(rho0, rho1);
    return ray;
  };
  // Azimuths: adaptive Gauss-Kronrod (7, 15), so that the kinks of the visible interval's ends
  // (a polygon's corners, where the horizon cuts the light, a lobe near the light's edge) are
  // resolved; an interval is accepted when G7 and K15 agree to tol of the whole.
  struct Piece {
    double lo, hi;
    glm::dvec3 k15;
    double err;
  };
  const auto kronrod = [&](double lo, double hi) {
    static constexpr double xk[8] = {0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                                     0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                                     0.207784955007898468, 0.0};
    static constexpr double wk[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                     0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                     0.204432940075298892, 0.209482141084727828};
    static constexpr double wg[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                                     0.417959183673469388};  // at xk[1], xk[3], xk[5], xk[7]
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    glm::dvec3 k(0.0), g(0.0);
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 y = i == 7 ? alongAzimuth(mid) : alongAzimuth(mid - half * xk[i]) + alongAzimuth(mid + half * xk[i]);
      k += wk[i] * y;
      if (i % 2 == 1) g += wg[i / 2] * y;
    }
    const glm::dvec3 diff = (k - g) * half;
    return Piece{lo, hi, k * half, std::max({std::abs(diff.x), std::abs(diff.y), std::abs(diff.z)})};
  };
  const double phiLo = periodic ? 0.0 : phiMid - phiHalf, phiHi = periodic ? 2.0 * kPiD : phiMid + phiHalf;
  // No azimuths (a light of no size seen from outside it): nothing to integrate, and the
  // stopping test below, relative to the range, could never pass.
  if (!(phiHi - phiLo > 0.0)) return glm::dvec3(0.0);
  const int initial = periodic ? 8 : 4;
  std::vector<Piece> todo, done;
  glm::dvec3 estimate(0.0);
  for (int i = 0; i < initial; ++i) {
    todo.push_back(kronrod(phiLo + (phiHi - phiLo) * i / initial, phiLo + (phiHi - phiLo) * (i + 1) / initial));
    estimate += todo.back().k15;
  }
  const double scale = std::max({std::abs(estimate.x), std::abs(estimate.y), std::abs(estimate.z)});
  const double tol = kAzimuthTolerance / double(q * q) * scale, range = phiHi - phiLo;
  while (!todo.empty()) {
    const Piece piece = todo.back();
    todo.pop_back();
    const double len = piece.hi - piece.lo;
    if (piece.err <= tol * len / range || len < range / 1024.0) {
      done.push_back(piece);
      continue;
    }
    const double mid = 0.5 * (piece.lo + piece.hi);
    todo.push_back(kronrod(piece.lo, mid));
    todo.push_back(kronrod(mid, piece.hi));
  }
  glm::dvec3 total(0.0);
  for (const Piece& piece : done) total += piece.k15;
  return total;
}

GaussLegendre polarRadialRule(int quality) { return GaussLegendre(kRadialNodes * std::max(quality, 1)); }

glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          LightIntegrand f, const void* ctx) {
  if (!lightKindSpec(L.kind).intersect || lightHasNoSize(L)) return integrateAbout(L, p, n, axis, width, quality, GaussLegendre(1), f, ctx);
  return integrateAbout(L, p, n, axis, width, quality, polarRadialRule(quality), f, ctx);
}

glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          const GaussLegendre& radial, LightIntegrand f, const void* ctx) {
  return integrateAbout(L, p, n, axis, width, quality, radial, f, nullptr, ctx);
}

glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          const GaussLegendre& radial, LightIntegrand f, LightIntegrandMany many, const void* ctx) {
  const LightKindSpec& spec = lightKindSpec(L.kind);
  const int q = std::max(quality, 1);
  if (!spec.intersect) return spec.integrate(L, p, n, radial, f, ctx);  // a delta light: its rule unread
  if (lightHasNoSize(L)) return glm::dvec3(0.0);
  if (!spec.arc) return integrateAboutSlow(L, p, n, axis, width, quality, f, ctx);
  Light unit = L;
  unit.emission = glm::vec3(1.0f);
  const glm::dvec3 r = glm::dot(n, axis) > 1e-9 ? glm::normalize(axis) : n;
  const glm::dvec3 e1 = perpendicularTo(r), e2 = glm::cross(r, e1);
  width = std::clamp(width, 1e-9, kPiD);

  // The light's bounding sphere as a cone seen from p (as integrateAboutSlow).
  const glm::dvec3 c(L.position);
  double R = L.radius;
  for (const glm::vec3& v : L.vertices) R = std::max(R, double(L.radius) + glm::length(glm::dvec3(v) - c));
  const glm::dvec3 toC = c - p;
  const double d = glm::length(toC);
  double rhoLo = 0.0, rhoHi = kPiD, phiMid = 0.0, phiHalf = kPiD;
  bool periodic = true;
  if (d > R * (1.0 + 1e-9)) {
    const double beta = std::asin(R / d), gamma = angleBetween(r, toC / d);
    rhoLo = std::max(gamma - beta, 0.0);
    rhoHi = std::min(gamma + beta, kPiD);
    if (gamma > beta && gamma + beta < kPiD) {
      periodic = false;
      const glm::dvec3 a = toC / d;
      phiMid = std::atan2(glm::dot(a, e2), glm::dot(a, e1));
      phiHalf = std::asin(std::min(std::sin(beta) / std::sin(gamma), 1.0));
    }
  }
  // The radial pieces' cuts width 2^k below pi, and tan of their halves (pi's: infinite).
  std::vector<double> tanHalf;
  for (double cut = width; cut < kPiD; cut *= 2.0) tanHalf.push_back(std::tan(0.5 * cut));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  tanHalf.push_back(kInf);
  // The nodes of the azimuths of one Kronrod piece, gathered so that the integrand runs over them
  // at once (many: in SIMD lanes), then f at each. At most tanHalf.size() radial pieces an
  // azimuth: room for 15 azimuths' nodes, not initialised.
  const size_t room = 15 * radial.x.size() * tanHalf.size();
  const std::unique_ptr<double[]> buffer(new double[7 * room]);
  double* const nx = buffer.get();
  double *const ny = nx + room, *const nz = ny + room, *const nw = nz + room, *const vr = nw + room, *const vg = vr + room,
                *const vb = vg + room;
  size_t count = 0;
  // The ends of the radial range as t = tan(rho / 2), monotonic in rho on [0, pi]: every end is
  // compared in t, so that no azimuth needs an arc tangent.
  const double tLo = std::tan(0.5 * rhoLo), tHi = rhoHi < kPiD ? std::tan(0.5 * rhoHi) : kInf;
  const double nr = glm::dot(n, r), ne1 = glm::dot(n, e1), ne2 = glm::dot(n, e2);
  constexpr double kTanLimitT = 1.7320508075688772;  // tan(kTanLimit / 2) = sqrt(3)
  // The nodes along one azimuth, their weights times scale (the azimuth map's Jacobian).
  const auto alongAzimuth = [&](double phi, double scale) {
    const double cp = std::cos(phi), sp = std::sin(phi);
    const glm::dvec3 e = cp * e1 + sp * e2;
    // The horizon along this great circle: n.w = A cos(rho) + B sin(rho) > 0 for rho < h =
    // atan2(A, -B), A = n.r > 0; tan(h / 2) = A / (|(A, B)| - B) = (|(A, B)| + B) / A, each
    // where it does not cancel.
    const double A = nr, B = cp * ne1 + sp * ne2, len = std::sqrt(A * A + B * B);
    const double tHorizon = B <= 0.0 ? A / (len - B) : (len + B) / A;
    if (!(std::min(tHi, tHorizon) > tLo)) return;
    double ta = 0.0, t1 = 0.0;
    if (spec.arcHalfTan) {
      if (!spec.arcHalfTan(unit, p, r, e, ta, t1)) return;
      ta = std::max(ta, tLo);
    } else {
      double a0 = 0.0, a1 = 0.0;
      if (!spec.arc(unit, p, r, e, a0, a1)) return;
      ta = a0 > rhoLo ? std::tan(0.5 * a0) : tLo;
      t1 = a1 < kPiD ? std::tan(0.5 * a1) : kInf;
    }
    t1 = std::min({t1, tHi, tHorizon});
    // Radial pieces graded from r: [0, w], [w, 2w], [2w, 4w], ... cut to [a0, a1]. Below
    // kTanLimit in t = tan(rho / 2), where w = ((1 - t^2) r + 2 t e) / (1 + t^2) and d omega =
    // 4 t / (1 + t^2)^2 dt dphi, no sine or cosine per node; beyond it, in rho.
    for (size_t k = 0; ta < t1; ++k) {
      if (tanHalf[k] <= ta) continue;
      const double tb = std::min(tanHalf[k], t1);
      if (tb <= kTanLimitT) {
        const double half = 0.5 * (tb - ta), mid = 0.5 * (tb + ta);
        const double rx = r.x, ry = r.y, rz = r.z, ex = e.x, ey = e.y, ez = e.z, w0 = 4.0 * half * scale;
        const double *const x = radial.x.data(), *const wt = radial.w.data();
        double *const X = nx + count, *const Y = ny + count, *const Z = nz + count, *const W = nw + count;
        const int m = int(radial.x.size());
#pragma omp simd
        for (int i = 0; i < m; ++i) {
          const double t = mid + half * x[i], tt = t * t, inv = 1.0 / (1.0 + tt), c = (1.0 - tt) * inv, sn = 2.0 * t * inv;
          X[i] = c * rx + sn * ex, Y[i] = c * ry + sn * ey, Z[i] = c * rz + sn * ez, W[i] = w0 * t * inv * inv * wt[i];
        }
        count += size_t(m);
      } else {
        const double a = 2.0 * std::atan(ta), b = tb < kInf ? 2.0 * std::atan(tb) : kPiD;
        const double half = 0.5 * (b - a), mid = 0.5 * (b + a);
        for (size_t i = 0; i < radial.x.size(); ++i) {
          const double rho = mid + half * radial.x[i], sr = std::sin(rho);
          const glm::dvec3 w = std::cos(rho) * r + sr * e;
          nx[count] = w.x, ny[count] = w.y, nz[count] = w.z, nw[count] = sr * half * radial.w[i] * scale;
          ++count;
        }
      }
      ta = tb;
    }
  };
  // f at every gathered node: by many at once where given, else one by one.
  const auto evaluate = [&]() {
    if (many) {
      many(nx, ny, nz, int(count), ctx, vr, vg, vb);
      return;
    }
    for (size_t i = 0; i < count; ++i) {
      const glm::dvec3 y = f(glm::dvec3(nx[i], ny[i], nz[i]), ctx);
      vr[i] = y.x, vg[i] = y.y, vb[i] = y.z;
    }
  };

  // Where the visible interval's ends turn or its length has a square-root end (which adaptive
  // quadrature would refine at length): kinkAzimuths.
  std::vector<double> cuts = kinkAzimuths(unit, p, n, e1, e2);
  // The range of azimuths: a turn from the first cut (r inside the cone), else the cone's.
  double lo = phiMid - phiHalf, hi = phiMid + phiHalf;
  for (double& x : cuts) x = periodic ? (x < 0.0 ? x + 2.0 * kPiD : x) : phiMid + std::remainder(x - phiMid, 2.0 * kPiD);
  std::sort(cuts.begin(), cuts.end());
  const bool mapped = !periodic || !cuts.empty();  // every piece's ends are cuts (or the cone's tangents)
  if (periodic) lo = cuts.empty() ? 0.0 : cuts.front(), hi = lo + 2.0 * kPiD;
  const double range = hi - lo;
  // No azimuths (a light too small for phiMid +- phiHalf to differ): nothing to integrate, and
  // the stopping test below, relative to the range, could never pass.
  if (!(range > 0.0)) return glm::dvec3(0.0);
  std::vector<double> ends{lo};
  for (double x : cuts)
    if (x > ends.back() + 1e-12 * range && x < hi - 1e-12 * range) ends.push_back(x);
  ends.push_back(hi);

  // On each piece [a, b] between cuts, phi = a + (b - a) S(u), S(u) = u^2 (3 - 2 u): a
  // square-root end becomes smooth (S' = 6 u (1 - u) vanishes there), and a kink is no worse.
  struct Piece {
    double a, b;    // the cut piece
    double lo, hi;  // u
    glm::dvec3 k15;
    double err;
  };
  const auto kronrod = [&](double a, double b, double ulo, double uhi) {
    const double half = 0.5 * (uhi - ulo), mid = 0.5 * (uhi + ulo);
    // The 15 azimuths' nodes: [from[j], from[j + 1]) at u = mid - half x[j] (j < 8), mid + half x[14 - j] (j > 7).
    size_t from[16];
    count = 0;
    const auto at = [&](double u) {
      if (!mapped) return alongAzimuth(a + (b - a) * u, b - a);
      alongAzimuth(a + (b - a) * u * u * (3.0 - 2.0 * u), (b - a) * 6.0 * u * (1.0 - u));
    };
    for (int j = 0; j < 15; ++j) {
      from[j] = count;
      at(j < 8 ? mid - half * kKronrodX[j] : mid + half * kKronrodX[14 - j]);
    }
    from[15] = count;
    evaluate();
    glm::dvec3 y[15];
    for (int j = 0; j < 15; ++j) {
      double sr = 0.0, sg = 0.0, sb = 0.0;
      for (size_t i = from[j]; i < from[j + 1]; ++i) sr += nw[i] * vr[i], sg += nw[i] * vg[i], sb += nw[i] * vb[i];
      y[j] = glm::dvec3(sr, sg, sb);
    }
    glm::dvec3 k(0.0), g(0.0);
    for (int i = 0; i < 8; ++i) {
      const glm::dvec3 yi = i == 7 ? y[7] : y[i] + y[14 - i];
      k += kKronrodW[i] * yi;
      if (i % 2 == 1) g += kGaussW[i / 2] * yi;
    }
    const glm::dvec3 diff = (k - g) * half;
    return Piece{a, b, ulo, uhi, k * half, std::max({std::abs(diff.x), std::abs(diff.y), std::abs(diff.z)})};
  };
  // At least an eighth (a quarter, within the cone) of the range a piece to begin with.
  const int initial = periodic ? 8 : 4;
  std::vector<Piece> todo, done;
  glm::dvec3 estimate(0.0);
  for (size_t j = 0; j + 1 < ends.size(); ++j) {
    const int parts = std::max(1, int(std::ceil((ends[j + 1] - ends[j]) / range * initial - 1e-9)));
    for (int i = 0; i < parts; ++i) {
      todo.push_back(kronrod(ends[j], ends[j + 1], double(i) / parts, double(i + 1) / parts));
      estimate += todo.back().k15;
    }
  }
  const double scale = std::max({std::abs(estimate.x), std::abs(estimate.y), std::abs(estimate.z)});
  const double tol = kAzimuthTolerance / double(q * q) * scale;
  while (!todo.empty()) {
    const Piece piece = todo.back();
    todo.pop_back();
    const double len = (piece.hi - piece.lo) * (piece.b - piece.a);  // its share of the range, in phi
    if (piece.err <= tol * len / range || len < range / 1024.0) {
      done.push_back(piece);
      continue;
    }
    const double mid = 0.5 * (piece.lo + piece.hi);
    todo.push_back(kronrod(piece.a, piece.b, piece.lo, mid));
    todo.push_back(kronrod(piece.a, piece.b, mid, piece.hi));
  }
  glm::dvec3 total(0.0);
  for (const Piece& piece : done) total += piece.k15;
  return total;
}

}  // namespace shadelab
