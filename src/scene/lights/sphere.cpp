// A sphere light of constant radiance L: the seed's E_L = pi (r^2/d^2) L at its centre, the exact
// horizon-clipped irradiance (Snyder 1996), and the reference over its visible cap.
// GLSL twin: glsl/scene/lights/sphere.glsl.
#include "scene/lights/sphere.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "scene/lights/quadrature.h"
#include "scene/scene.h"

namespace shadelab {
using conv::kPiD;
using namespace light_quadrature;

// RTR 4th ed. §10.1: E_L = pi r^2/d^2 L (r^2/d^2 capped at 1 on or inside the sphere).
glm::vec3 sphereCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  const float r2 = L.radius * L.radius;
  return conv::kPi * L.emission * (d2 > r2 ? r2 / d2 : (r2 > 0.0f ? 1.0f : 0.0f));
}

// Snyder 1996, "Area light sources for real-time graphics"; Frostbite 2014 §4.7.2 form.
double sphereIrradianceExact(double sin2Sigma, double cosTheta) {
  if (!(sin2Sigma > 0.0)) return 0.0;  // zero radius (or NaN): no light
  if (sin2Sigma > 1.0) return kPiD;    // inside: light from every direction
  if (sin2Sigma == 1.0) return kPiD * (1.0 + cosTheta) / 2.0;  // on the sphere: a half-space of light
  if (cosTheta * cosTheta > sin2Sigma) return kPiD * sin2Sigma * std::max(cosTheta, 0.0);  // wholly above or below
  const double sinTheta = std::sqrt(std::max(1.0 - cosTheta * cosTheta, 0.0));
  const double x = std::max(std::sqrt(1.0 / sin2Sigma - 1.0), 1e-7);  // 1/s2 may round to 1
  const double y = std::clamp(-x * cosTheta / sinTheta, -1.0, 1.0);
  const double s = sinTheta * std::sqrt(1.0 - y * y);
  return std::max((cosTheta * std::acos(y) - x * s) * sin2Sigma + std::atan(s / x), 0.0);
}

bool sphereIntersect(const Light& L, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) {
  radiance = L.emission;
  return intersectSphere(ro, rd, L.position, L.radius, t);
}

namespace {
double sphereExact(const Light& L, glm::dvec3 p, glm::dvec3 n) {
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d2 = glm::dot(toLight, toLight), r2 = double(L.radius) * L.radius;
  if (d2 <= 0.0) return r2 > 0.0 ? kPiD : 0.0;
  return sphereIrradianceExact(r2 / d2, glm::dot(n, toLight) / std::sqrt(d2));
}

// The spherical cap of directions around unit a out to angle alphaMax, in (alpha, phi) with
// d omega = sin(alpha) dalpha dphi (smooth in alpha, unlike cos(alpha) at the axis); phi from
// the normal's side t, so the horizon clips phi to [-w, w].
glm::dvec3 integrateCap(glm::dvec3 a, double alphaMax, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                        const void* ctx) {
  const double cosT = std::clamp(glm::dot(n, a), -1.0, 1.0), sinT = std::sqrt(1.0 - cosT * cosT);
  const glm::dvec3 t = sinT > 1e-12 ? (n - cosT * a) / sinT : perpendicular(a), b = glm::cross(a, t);
  glm::dvec3 acc(0.0);
  // A ring first touches the horizon at alpha = |pi/2 - theta| (and pi - that): the inner
  // integral has a kink there.
  const double kink = std::abs(0.5 * kPiD - std::acos(cosT));
  piecewise(0.0, alphaMax, {kink, kPiD - kink}, rule, [&](double alpha) {
    const double u = std::cos(alpha), sinA = std::sin(alpha);
    const double w = visibleHalfArc(u * cosT, sinA * sinT);
    glm::dvec3 ring(0.0);
    for (size_t j = 0; j < rule.x.size(); ++j) {
      const double phi = w * rule.x[j];
      ring += f(u * a + sinA * (std::cos(phi) * t + std::sin(phi) * b), ctx) * (w * rule.w[j]);
    }
    return ring * sinA;
  }, acc);
  return acc;
}

glm::dvec3 sphereIntegrate(const Light& L, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                           const void* ctx) {
  const double r = L.radius;
  if (!(r > 0.0)) return glm::dvec3(0.0);
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  // Outside: the cap alpha <= asin(r/d); on or inside the sphere: a hemisphere or every direction.
  const double alphaMax = d > r ? std::asin(r / d) : (d == r ? 0.5 * kPiD : kPiD);
  const glm::dvec3 a = d > 1e-12 ? toLight / d : n;
  return integrateCap(a, alphaMax, n, rule, f, ctx);
}
// The great circle meets the cap a . w >= cos(beta) where A cos(rho) + B sin(rho) = M cos(rho -
// rho_c) >= cos(beta): rho within acos(cos(beta) / M) of rho_c.
bool sphereArc(const Light& L, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1) {
  const double radius = L.radius;
  if (!(radius > 0.0)) return false;
  const glm::dvec3 toLight = glm::dvec3(L.position) - p;
  const double d = glm::length(toLight);
  if (!(d > radius)) {  // on or inside the sphere: every direction
    rho0 = 0.0, rho1 = kPiD;
    return true;
  }
  const glm::dvec3 a = toLight / d;
  const double cosBeta = std::sqrt(std::max(0.0, 1.0 - (radius / d) * (radius / d)));
  const double A = glm::dot(r, a), B = glm::dot(e, a), M = std::sqrt(A * A + B * B);
  if (!(M > cosBeta)) return false;
  // rho_c in (-pi, pi]: a cap across rho = pi lies at rho_c + 2 pi (half < pi / 2, so one of the two).
  const double centre = std::atan2(B, A), half = std::acos(std::min(cosBeta / M, 1.0));
  for (double c : {centre, centre + 2.0 * kPiD}) {
    rho0 = std::max(c - half, 0.0), rho1 = std::min(c + half, kPiD);
    if (rho1 > rho0) return true;
  }
  return false;
}
}  // namespace

namespace {
LightPlace spherePlace(const Light& L, glm::vec3 p) {
  return insideCapsule(L.position - p, glm::vec3(0.0f), L.radius) ? LightPlace::Inside : LightPlace::Apart;
}
// The benchmarks' sphere: radius 0.3 m.
Light sphereBuild(glm::vec3 centre, glm::vec3, float) {
  Light L;
  L.position = centre;
  L.radius = 0.3f;
  return L;
}
}  // namespace

namespace light_kinds {
const LightKindSpec& sphere() {
  static const LightKindSpec k{
      .kind = LightKind::Sphere,
      .name = "sphere",
      .summary = "a sphere of constant radiance L (seen as a disc from everywhere outside it)",
      .sides = "emits to every side",
      .strength = {"radiance", "W/(m^2 sr)", "L, constant over the surface"},
      .params = {LightParam::point("position", &Light::position, "its centre"),
                 LightParam::length("radius", &Light::radius, 0, 1e3, "its radius (0: no light)")},
      .example = {.kind = LightKind::Sphere, .position = {1.5f, 1.5f, 1.0f}, .direction = {0, 1, 0}, .radius = 0.3f, .emission = glm::vec3(8.0f)},
      .glsl = "scene/lights/sphere.glsl",
      .glslPrefix = "sphere",
      .centreIrradiance = sphereCentreIrradiance,
      .exactIrradiance = sphereExact,
      .intersect = sphereIntersect,
      .integrate = sphereIntegrate,
      .arc = sphereArc,
      .place = spherePlace,
      .build = sphereBuild,
  };
  return k;
}
}  // namespace light_kinds

}  // namespace shadelab
