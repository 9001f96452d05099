// GGX under any light kind, about the lobe's peak (area_reference.h).
#include "lighting/area_reference.h"

#include <algorithm>
#include <cmath>

#include "brdf/ggx.h"
#include "core/conventions.h"
#include "scene/lights/polar.h"

namespace shadelab {
using conv::kPiD;

glm::dvec3 ggxTimesCosine(const glm::dvec3& omega, const void* lobe) {
  const GgxLobe& x = *static_cast<const GgxLobe*>(lobe);
  return ggx::ggxSpecular(x.n, x.v, omega, x.f0, x.alpha) * std::max(glm::dot(x.n, omega), 0.0);
}

namespace {
GgxLobe lobeOf(glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double roughness) {
  return GgxLobe{n, v, f0, ggx::alphaFromRoughness(roughness)};
}
// The lobe is 2 alpha wide in the plane of incidence and 2 alpha n.v across it (|v + l| = 2 n.v).
double lobeWidth(const GgxLobe& x) { return x.alpha * std::max(glm::dot(x.n, x.v), 0.02); }
glm::dvec3 mirrorOf(glm::dvec3 n, glm::dvec3 v) { return 2.0 * glm::dot(n, v) * n - v; }

// Lambert plus GGX times the cosine, ctx: a LambertGgx (the diffuse part with the specular, over
// the same nodes, where the kind has no closed-form irradiance).
struct LambertGgx {
  GgxLobe lobe;
  glm::dvec3 diffuse;  // albedo / pi
};
glm::dvec3 lambertGgxTimesCosine(const glm::dvec3& omega, const void* ctx) {
  const LambertGgx& x = *static_cast<const LambertGgx*>(ctx);
  const double c = std::max(glm::dot(x.lobe.n, omega), 0.0);
  return (x.diffuse + ggx::ggxSpecular(x.lobe.n, x.lobe.v, omega, x.lobe.f0, x.lobe.alpha)) * c;
}
}  // namespace

glm::dvec3 ggxSpecularFromLight(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0,
                                double roughness, int quality) {
  const GgxLobe ctx = lobeOf(n, v, f0, roughness);
  return integrateAbout(L, p, n, mirrorOf(n, v), lobeWidth(ctx), quality, ggxTimesCosine, &ctx);
}

GgxReferenceRules::GgxReferenceRules(int q)
    : quality(std::max(q, 1)), light(kReferenceOrder * std::max(q, 1)), radial(polarRadialRule(q)) {}

glm::dvec3 ggxUnderLightsReference(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                   const GgxMaterial& m, const GgxReferenceRules& rules) {
  glm::dvec3 sum(0.0);
  const LambertGgx ctx{lobeOf(n, v, m.f0, m.roughness), m.albedo / kPiD};
  const glm::dvec3 mirror = mirrorOf(n, v);
  const double width = lobeWidth(ctx.lobe);
  for (const Light& L : lights) {
    const LightKindSpec& k = lightKindSpec(L.kind);
    glm::dvec3 f(0.0);
    if (k.exactIrradiance || !k.intersect) {
      // A black albedo (a metal, or the specular alone) skips the diffuse part: it is exactly 0.
      const bool diffuse = m.albedo != glm::dvec3(0.0);
      const double e = !diffuse ? 0.0 : k.exactIrradiance ? k.exactIrradiance(L, p, n) : -1.0;
      const glm::dvec3 irradiance = e >= 0.0 ? glm::dvec3(e) : k.integrate(L, p, n, rules.light, clampedCosine, &n);
      f = ctx.diffuse * irradiance + integrateAbout(L, p, n, mirror, width, rules.quality, rules.radial, ggxTimesCosine, &ctx.lobe);
    } else {
      f = integrateAbout(L, p, n, mirror, width, rules.quality, rules.radial, lambertGgxTimesCosine, &ctx);
    }
    sum += glm::dvec3(L.emission) * f;
  }
  return sum;
}

glm::dvec3 ggxUnderLightsReference(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                   const GgxMaterial& m, int quality) {
  return ggxUnderLightsReference(lights, p, n, v, m, GgxReferenceRules(quality));
}

glm::dvec3 ggxSpecularFromLightSlow(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0,
                                    double roughness, int quality) {
  const GgxLobe ctx = lobeOf(n, v, f0, roughness);
  return integrateAboutSlow(L, p, n, mirrorOf(n, v), lobeWidth(ctx), quality, ggxTimesCosine, &ctx);
}

glm::dvec3 ggxUnderLightsReferenceSlow(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                       const GgxMaterial& m, int quality) {
  const GaussLegendre rule(kReferenceOrder * std::max(quality, 1));
  glm::dvec3 sum(0.0);
  for (const Light& L : lights) {
    glm::dvec3 irradiance(0.0);
    if (m.albedo != glm::dvec3(0.0)) {
      if (L.kind == LightKind::Tube && !lightHasNoSize(L)) {
        // The tube's own quadrature (about its centre, graded from its angular radius), by the slow polar rule.
        const glm::dvec3 toC = glm::dvec3(L.position) - p;
        const double d = glm::length(toC), reach = double(L.radius) + 0.5 * glm::length(glm::dvec3(L.vertices[1] - L.vertices[0]));
        irradiance = integrateAboutSlow(L, p, n, d > 0.0 ? toC / d : n, d > reach ? std::asin(reach / d) : 0.5 * kPiD,
                                        std::max(quality, 1), clampedCosine, &n);
      } else {
        irradiance = lightKindSpec(L.kind).integrate(L, p, n, rule, clampedCosine, &n);
      }
    }
    sum += glm::dvec3(L.emission) * (m.albedo / kPiD * irradiance + ggxSpecularFromLightSlow(L, p, n, v, m.f0, m.roughness, quality));
  }
  return sum;
}

}  // namespace shadelab
