// The reference for a sharp BRDF lobe under any light kind: the integral of f over the part of
// a light seen from p above the horizon, in polar coordinates about the lobe's peak, so that a
// lobe far narrower than the light (GGX at roughness 0.05: alpha = 0.0025) is resolved where a
// quadrature laid over the light misses it. Used by the ggx technique's reference and by any
// technique that shades GGX from area lights (ltc, representative-point). Not a technique.
//
// Method: scene/lights/polar.h's quadrature about the mirror direction, graded from the lobe's
// width; the diffuse part is each kind's own integrate. Own error: quality 1 against 4
// (tests/test_area_reference.cpp).
#pragma once
#include <glm/glm.hpp>
#include <span>

#include "scene/lights.h"

namespace shadelab {

// The specular integrand (scene/lights.h: LightIntegrand): GGX's D V F times max(n.omega, 0),
// ctx: a GgxLobe.
struct GgxLobe {
  glm::dvec3 n, v, f0;
  double alpha;
};
glm::dvec3 ggxTimesCosine(const glm::dvec3& omega, const void* lobe);
// The same at many directions at once, in SIMD lanes (scene/lights/polar.h: LightIntegrandMany).
void ggxTimesCosineMany(const double* x, const double* y, const double* z, int count, const void* lobe, double* r, double* g,
                        double* b);

// The GGX specular (ggx_microfacet.h: D V F, alpha = roughness^2) times n.omega integrated over L's visible
// part, per unit emission, about the mirror direction of v. n, v unit, v above the horizon.
glm::dvec3 ggxSpecularFromLight(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0,
                                double roughness, int quality);

// Lambert diffuse + GGX specular: f = albedo/pi + D V F.
struct GgxMaterial {
  glm::dvec3 albedo, f0;
  double roughness;
};
// The exact radiance from the lights: sum_k emission_k (albedo/pi E_k + the specular integral).
// The Gauss-Legendre rules of a reference at quality q, made once per frame (making them costs
// about as much as a pixel's integrals): the kinds' own integrate's and the polar radial one.
struct GgxReferenceRules {
  explicit GgxReferenceRules(int quality);
  int quality;
  GaussLegendre light, radial;
};
// The diffuse part in closed form where the kind has one (exactIrradiance), else with the
// specular over the same polar nodes (a drawn kind: the disc, the tube) or by the kind's
// integrate (a delta light).
glm::dvec3 ggxUnderLightsReference(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                   const GgxMaterial& m, const GgxReferenceRules& rules);
glm::dvec3 ggxUnderLightsReference(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                   const GgxMaterial& m, int quality);

// The same, as first made: the slow check (integrateAboutSlow; every diffuse part by quadrature).
glm::dvec3 ggxSpecularFromLightSlow(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0,
                                    double roughness, int quality);
glm::dvec3 ggxUnderLightsReferenceSlow(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, glm::dvec3 v,
                                       const GgxMaterial& m, int quality);

}  // namespace shadelab
