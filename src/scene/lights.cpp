#include "scene/lights.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/error.h"

namespace shadelab {

namespace {
using conv::kPiD;
}

LightKind parseLightKind(const std::string& s) {
  if (s == "point") return LightKind::Point;
  if (s == "directional") return LightKind::Directional;
  if (s == "sphere") return LightKind::Sphere;
  if (s == "disc") return LightKind::Disc;
  throw Error("unknown light kind '" + s + "' (known: point, directional, sphere, disc)");
}

const char* lightKindName(LightKind k) {
  switch (k) {
    case LightKind::Point: return "point";
    case LightKind::Directional: return "directional";
    case LightKind::Sphere: return "sphere";
    case LightKind::Disc: return "disc";
  }
  return "?";
}

std::vector<Light> defaultLightRig() {
  // Keep in step with the [[lights]] of config/default.toml (tests/test_lights.cpp checks).
  return {
      {LightKind::Sphere, {1.6f, 1.4f, 1.2f}, {0, 1, 0}, 0.35f, glm::vec3(1.0f, 0.9f, 0.75f) * 10.0f},
      {LightKind::Sphere, {-1.5f, -0.7f, 0.5f}, {0, 1, 0}, 0.4f, glm::vec3(0.6f, 0.75f, 1.0f) * 6.0f},
      {LightKind::Disc, {0.0f, 2.2f, 0.3f}, {0, -1, 0}, 0.5f, glm::vec3(1.0f) * 4.0f},
  };
}

// RTR 4th ed. §10.1 (sphere: E_L = pi r^2/d^2 L); Frostbite 2014 §4.7.2 (disc, facing form).
glm::vec3 lightCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  if (L.kind == LightKind::Directional) {
    l = L.direction;
    return L.emission;
  }
  const glm::vec3 toLight = L.position - p;
  const float d2 = glm::dot(toLight, toLight);
  l = d2 > 1e-20f ? toLight / std::sqrt(d2) : n;
  const float r2 = L.radius * L.radius;
  switch (L.kind) {
    case LightKind::Point: return d2 > 1e-20f ? L.emission / d2 : glm::vec3(0.0f);
    case LightKind::Sphere: return conv::kPi * L.emission * (d2 > r2 ? r2 / d2 : (r2 > 0.0f ? 1.0f : 0.0f));
    case LightKind::Disc:
      return r2 > 0.0f ? conv::kPi * L.emission * (r2 / (r2 + d2)) * std::max(glm::dot(L.direction, -l), 0.0f)
                       : glm::vec3(0.0f);
    default: return glm::vec3(0.0f);
  }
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

GaussLegendre::GaussLegendre(int n) : x(n), w(n) {
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPiD * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

namespace {

// A unit vector perpendicular to unit a.
glm::dvec3 perpendicular(glm::dvec3 a) {
  const glm::dvec3 h = std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(a, h));
}

// Half-width of the visible arc of a ring: points g + rA cos(psi) > 0 for psi in [-w, w].
double visibleHalfArc(double g, double rA) {
  if (rA <= 1e-300) return g > 0.0 ? kPiD : 0.0;
  const double c = -g / rA;
  if (c <= -1.0) return kPiD;
  if (c >= 1.0) return 0.0;
  return std::acos(c);
}

// Integrates over [lo, hi] split at the breakpoints (each piece gets the full rule).
template <class F>
void piecewise(double lo, double hi, std::initializer_list<double> breaks, const GaussLegendre& rule, F&& f,
                 glm::dvec3& acc) {
  std::vector<double> cuts{lo};
  for (double b : breaks)
    if (b > lo && b < hi) cuts.push_back(b);
  cuts.push_back(hi);
  std::sort(cuts.begin(), cuts.end());
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double half = 0.5 * (cuts[k + 1] - cuts[k]), mid = 0.5 * (cuts[k + 1] + cuts[k]);
    for (size_t i = 0; i < rule.x.size(); ++i) acc += f(mid + half * rule.x[i]) * (half * rule.w[i]);
  }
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

// A one-sided disc (centre c, unit normal m, radius R) seen from p, over its area in polar
// coordinates: d omega = h / |q - p|^3 dA with h = m.(p - c); the horizon is a line on the disc.
glm::dvec3 integrateDisc(glm::dvec3 c, glm::dvec3 m, double R, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                         LightIntegrand f, const void* ctx) {
  const double h = glm::dot(m, p - c);
  if (!(h > 0.0) || !(R > 0.0)) return glm::dvec3(0.0);  // behind the disc or in its plane
  const double g = glm::dot(n, c - p);
  const glm::dvec3 nt = n - glm::dot(n, m) * m;
  const double A = glm::length(nt);
  const glm::dvec3 t = A > 1e-12 ? nt / A : perpendicular(m), b = glm::cross(m, t);
  glm::dvec3 acc(0.0);
  piecewise(0.0, R, {A > 1e-12 ? std::abs(g) / A : -1.0}, rule, [&](double rho) {
    const double w = visibleHalfArc(g, rho * A);
    glm::dvec3 ring(0.0);
    for (size_t j = 0; j < rule.x.size(); ++j) {
      const double psi = w * rule.x[j];
      const glm::dvec3 v = c + rho * (std::cos(psi) * t + std::sin(psi) * b) - p;
      const double len = glm::length(v);
      ring += f(v / len, ctx) * (h / (len * len * len) * rho * w * rule.w[j]);
    }
    return ring;
  }, acc);
  return acc;
}

}  // namespace

glm::dvec3 integrateLights(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                           LightIntegrand f, const void* ctx, bool sphereOnly) {
  glm::dvec3 sum(0.0);
  for (const Light& L : lights) {
    if (sphereOnly && L.kind != LightKind::Sphere) continue;
    const glm::dvec3 c(L.position), e(L.emission);
    const glm::dvec3 toLight = c - p;
    const double d = glm::length(toLight), r = L.radius;
    switch (L.kind) {
      case LightKind::Directional: {
        const glm::dvec3 l = glm::normalize(glm::dvec3(L.direction));
        if (glm::dot(n, l) > 0.0) sum += e * f(l, ctx);
        break;
      }
      case LightKind::Point:
        if (d > 1e-10 && glm::dot(n, toLight) > 0.0) sum += e / (d * d) * f(toLight / d, ctx);
        break;
      case LightKind::Sphere: {
        if (!(r > 0.0)) break;
        // Outside: the cap alpha <= asin(r/d); on or inside the sphere: a hemisphere or every direction.
        const double alphaMax = d > r ? std::asin(r / d) : (d == r ? 0.5 * kPiD : kPiD);
        const glm::dvec3 a = d > 1e-12 ? toLight / d : n;
        sum += e * integrateCap(a, alphaMax, n, rule, f, ctx);
        break;
      }
      case LightKind::Disc:
        sum += e * integrateDisc(c, glm::normalize(glm::dvec3(L.direction)), r, p, n, rule, f, ctx);
        break;
    }
  }
  return sum;
}

glm::dvec3 referenceIrradiance(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                               bool sphereOnly) {
  const LightIntegrand cosine = [](const glm::dvec3& w, const void* ctx) {
    return glm::dvec3(std::max(glm::dot(*static_cast<const glm::dvec3*>(ctx), w), 0.0));
  };
  return integrateLights(lights, p, n, rule, cosine, &n, sphereOnly);
}

}  // namespace shadelab
