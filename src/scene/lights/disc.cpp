// A one-sided disc light of constant radiance L: the seed's view at its centre in the facing
// form exact on its axis (Frostbite 2014 §4.7.2), and the reference over its area above the
// horizon. GLSL twin: glsl/scene/lights/disc.glsl.
#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "scene/lights/quadrature.h"

namespace shadelab {
using namespace light_quadrature;

// Frostbite 2014 §4.7.2: E_L = pi L r^2/(r^2 + d^2) max(m.(-l), 0), exact on the disc's axis.
glm::vec3 discCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  const float r2 = L.radius * L.radius;
  return r2 > 0.0f ? conv::kPi * L.emission * (r2 / (r2 + d2)) * std::max(glm::dot(L.direction, -l), 0.0f)
                   : glm::vec3(0.0f);
}

bool discIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) {
  const glm::vec3 m = glm::normalize(L.direction);  // as the renderer uploads it
  const float dn = glm::dot(rd, m);
  t = 0.0f;
  if (!(std::abs(dn) > 1e-8f)) return false;
  t = glm::dot(L.position - ro, m) / dn;
  const glm::vec3 q = ro + t * rd - L.position;
  radiance = dn > 0.0f ? glm::vec3(0.0f) : L.emission;  // the unlit back is black
  return t > 1e-4f && glm::dot(q, q) <= L.radius * L.radius;
}

namespace {
// Over the disc's area in polar coordinates: d omega = h / |q - p|^3 dA with h = m.(p - c); the
// horizon is a line on the disc.
glm::dvec3 discIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                         const void* ctx) {
  const glm::dvec3 c(L.position), m = glm::normalize(glm::dvec3(L.direction));
  const double R = L.radius, h = glm::dot(m, p - c);
  if (!(h > 0.0) || !(R > 0.0)) return glm::dvec3(0.0);  // behind the disc or in its plane
  const double g = glm::dot(n, c - p);
  const glm::dvec3 nt = n - glm::dot(n, m) * m;
  const double A = glm::length(nt);
  const glm::dvec3 t = A > 1e-12 ? nt / A : perpendicular(m), b = glm::cross(m, t);
  // The integrand is steep within h of the foot of p (at radius rhoF, angle psiF): rho and psi
  // are graded about it (quadrature.h: gradedBreaks), besides the horizon's kink at |g| / A.
  const glm::dvec3 foot = p - h * m - c;
  const double rhoF = glm::length(foot), psiF = std::atan2(glm::dot(foot, b), glm::dot(foot, t));
  std::vector<double> rhoBreaks = gradedBreaks(rhoF, h, 0.0, R, true);
  if (A > 1e-12) rhoBreaks.push_back(std::abs(g) / A);
  glm::dvec3 acc(0.0);
  piecewise(0.0, R, rhoBreaks, rule, [&](double rho) {
    const double w = visibleHalfArc(g, rho * A);
    glm::dvec3 ring(0.0);
    if (!(w > 0.0)) return ring;
    piecewise(-w, w, gradedBreaks(psiF, h / std::max(rho, 1e-300), -w, w, true), rule, [&](double psi) {
      const glm::dvec3 v = c + rho * (std::cos(psi) * t + std::sin(psi) * b) - p;
      const double len = glm::length(v);
      return f(v / len, ctx) * (h / (len * len * len) * rho);
    }, ring);
    return ring;
  }, acc);
  return acc;
}
}  // namespace

namespace {
// Along the great circle u(rho) = cos(rho) r + sin(rho) e, u reaches the disc (centre c, unit
// normal m, radius R) from p on its lit side when x = u.m < 0 and the hit t u, t = s / x with
// s = m.(c - p), lies within R of c - p = D: |s u - x D|^2 <= R^2 x^2, i.e.
// g = s^2 - 2 s x (u.D) + (|D|^2 - R^2) x^2 <= 0, a quadratic form in (cos rho, sin rho), so
// g = P + Qc cos(2 rho) + Qs sin(2 rho): the cone's two nappes, one interval each per turn;
// x < 0 picks the front one.
bool discArc(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1) {
  const double R = L.radius;
  if (!(R > 0.0)) return false;
  const glm::dvec3 m = glm::normalize(glm::dvec3(L.direction)), D = glm::dvec3(L.position) - p;
  const double s = glm::dot(m, D);
  if (!(s < 0.0)) return false;  // on the plane or behind it: the unlit back
  const double X1 = glm::dot(r, m), X2 = glm::dot(e, m), Y1 = glm::dot(r, D), Y2 = glm::dot(e, D);
  const double k = glm::dot(D, D) - R * R;
  const double a11 = -2.0 * s * X1 * Y1 + k * X1 * X1, a22 = -2.0 * s * X2 * Y2 + k * X2 * X2;
  const double a12 = -s * (X1 * Y2 + X2 * Y1) + k * X1 * X2;
  const double P = s * s + 0.5 * (a11 + a22), Qc = 0.5 * (a11 - a22), Qs = a12, K = std::sqrt(Qc * Qc + Qs * Qs);
  if (!(K > 1e-300) || -P <= -K) return false;  // g > 0 on the whole circle
  if (-P >= K) {  // g <= 0 everywhere: p on the disc itself, the front half-circle
    rho0 = 0.0, rho1 = conv::kPiD;
    return true;
  }
  // g <= 0 where 2 rho - psi lies in [gamma, 2 pi - gamma] (mod 2 pi): rho in I + j pi.
  const double psi = std::atan2(Qs, Qc), gamma = std::acos(std::clamp(-P / K, -1.0, 1.0));
  const double lo = 0.5 * (psi + gamma), hi = 0.5 * (psi + 2.0 * conv::kPiD - gamma);
  for (int j = -3; j <= 3; ++j) {
    const double a = lo + j * conv::kPiD, b = hi + j * conv::kPiD, mid = 0.5 * (a + b);
    if (!(X1 * std::cos(mid) + X2 * std::sin(mid) < 0.0)) continue;  // the back nappe
    rho0 = std::max(a, 0.0), rho1 = std::min(b, conv::kPiD);
    if (rho1 > rho0) return true;
  }
  return false;
}
}  // namespace

namespace light_kinds {
const LightKindSpec& disc() {
  static const LightKindSpec k{
      .kind = LightKind::Disc,
      .name = "disc",
      .summary = "a one-sided disc of constant radiance L, lit on the side its normal points to",
      .strength = {"radiance", "W/(m^2 sr)", "L, constant over the lit side"},
      .params = {LightParam::point("position", &Light::position, "its centre"),
                 LightParam::direction("normal", &Light::direction, "the lit side's normal"),
                 LightParam::length("radius", &Light::radius, 0, 1e3, "its radius (0: no light)")},
      .example = {.kind = LightKind::Disc, .position = {0.0f, 2.0f, 0.5f}, .direction = {0, -1, 0}, .radius = 0.4f, .emission = glm::vec3(4.0f)},
      .glsl = "scene/lights/disc.glsl",
      .glslPrefix = "disc",
      .centreIrradiance = discCentreIrradiance,
      .intersect = discIntersect,
      .integrate = discIntegrate,
      .arc = discArc,
      .place = planarLightPlace,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
