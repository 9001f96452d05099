// GGX under any light kind, about the lobe's peak (area_reference.h).
#include "lighting/area_reference.h"

#include <algorithm>
#include <cmath>

#include "brdf/ggx_microfacet.h"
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

// (diffuse + ggx::ggxSpecular) times max(n.omega, 0) at many directions, each step as
// ggxSpecular's, in SIMD lanes: the polar quadrature's nodes cost most of a reference's time.
// GCC leaves the loop scalar under -ftrapping-math (a select may not hide an FP exception);
// the lab never traps, so it is built without it (as glossy/ggx_full_integral.cpp's centreSums),
// calling builtins only; an AVX-512 or AVX2 clone is picked at load time.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC push_options
#pragma GCC optimize("no-trapping-math")
#endif
#if defined(__x86_64__)
#define SHADELAB_GGX_CLONES target_clones("avx512f", "avx2", "default")
#else  // WebAssembly (the page) and other targets: one plain build
#define SHADELAB_GGX_CLONES
#endif
struct LobeConsts {
  double nx, ny, nz, vx, vy, vz, nv, a2, f0r, f0g, f0b, dr, dg, db;
};
__attribute__((noinline, SHADELAB_GGX_CLONES)) void ggxCosineMany(const LobeConsts& k, const double* __restrict X,
                                                                  const double* __restrict Y, const double* __restrict Z, int count,
                                                                  double* __restrict R, double* __restrict G, double* __restrict B) {
  const double nx = k.nx, ny = k.ny, nz = k.nz, vx = k.vx, vy = k.vy, vz = k.vz, nv = k.nv, a2 = k.a2;
  const double sqV = nv > 0.0 ? __builtin_sqrt(nv * nv * (1.0 - a2) + a2) : 0.0;
  const double invPi = 1.0 / kPiD;
#pragma omp simd
  for (int i = 0; i < count; ++i) {
    const double wx = X[i], wy = Y[i], wz = Z[i];
    const double nl = nx * wx + ny * wy + nz * wz;
    const double hx = vx + wx, hy = vy + wy, hz = vz + wz, len = __builtin_sqrt(hx * hx + hy * hy + hz * hz);
    const bool lit = (nl > 0.0) & (nv > 0.0) & (len > 1e-12);
    const double inv = 1.0 / (lit ? len : 1.0);
    const double ux = hx * inv, uy = hy * inv, uz = hz * inv;
    const double cx = ny * uz - nz * uy, cy = nz * ux - nx * uz, cz = nx * uy - ny * ux;
    const double nh = nx * ux + ny * uy + nz * uz, vh = vx * ux + vy * uy + vz * uz;
    const double t = (cx * cx + cy * cy + cz * cz) + a2 * nh * nh;
    const double nlLit = lit ? nl : 1.0;
    const double vis = 0.5 / (nlLit * sqV + nv * __builtin_sqrt(nlLit * nlLit * (1.0 - a2) + a2));
    const double dv = (lit & (nh > 0.0)) ? a2 * invPi / (t * t) * vis : 0.0;
    const double x0 = 1.0 - vh, x = x0 < 0.0 ? 0.0 : (x0 > 1.0 ? 1.0 : x0), x2 = x * x, fc = x2 * x2 * x;
    const double c = nl > 0.0 ? nl : 0.0;
    R[i] = (k.dr + dv * (k.f0r + (1.0 - k.f0r) * fc)) * c;
    G[i] = (k.dg + dv * (k.f0g + (1.0 - k.f0g) * fc)) * c;
    B[i] = (k.db + dv * (k.f0b + (1.0 - k.f0b) * fc)) * c;
  }
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC pop_options
#endif

LobeConsts constsOf(const GgxLobe& x, glm::dvec3 diffuse) {
  return {x.n.x, x.n.y, x.n.z, x.v.x, x.v.y, x.v.z, glm::dot(x.n, x.v), x.alpha * x.alpha, x.f0.x, x.f0.y, x.f0.z,
          diffuse.x, diffuse.y, diffuse.z};
}
// lambertGgxTimesCosine, many at once (scene/lights/polar.h).
void lambertGgxTimesCosineMany(const double* x, const double* y, const double* z, int count, const void* ctx, double* r,
                               double* g, double* b) {
  const LambertGgx& l = *static_cast<const LambertGgx*>(ctx);
  ggxCosineMany(constsOf(l.lobe, l.diffuse), x, y, z, count, r, g, b);
}
}  // namespace

void ggxTimesCosineMany(const double* x, const double* y, const double* z, int count, const void* lobe, double* r, double* g,
                        double* b) {
  ggxCosineMany(constsOf(*static_cast<const GgxLobe*>(lobe), glm::dvec3(0.0)), x, y, z, count, r, g, b);
}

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
      f = ctx.diffuse * irradiance + integrateAbout(L, p, n, mirror, width, rules.quality, rules.radial, ggxTimesCosine, ggxTimesCosineMany, &ctx.lobe);
    } else {
      f = integrateAbout(L, p, n, mirror, width, rules.quality, rules.radial, lambertGgxTimesCosine, lambertGgxTimesCosineMany, &ctx);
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
