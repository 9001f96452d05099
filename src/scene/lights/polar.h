// The integral of f over the part of a drawn light seen from p above the horizon, in polar
// coordinates about a chosen direction: about a sharp BRDF lobe's peak (GGX at roughness 0.05,
// alpha = 0.0025, far narrower than the light: lighting/area_reference.h), or about a light's
// centre (the tube's irradiance). Works for every kind with a drawn shape; a delta light gives
// its kind's integrate.
//
// Method: directions w(rho, phi) = cos(rho) r + sin(rho) (cos(phi) e1 + sin(phi) e2) about r,
// d omega = sin(rho) d rho d phi. Per azimuth the light's visible part is one interval of rho
// (a convex light seen from outside it, cut by the horizon, is a convex set of directions), in
// closed form (LightKindSpec::arc); rho is integrated by Gauss-Legendre on pieces graded
// geometrically from width ([0, w], [w, 2w], [2w, 4w], ...), each smooth at its own scale, in
// t = tan(rho / 2) below 2 pi / 3 (no sine or cosine per node). Azimuths: over a turn when r is
// inside the light's bounding cone, else over the cone's, cut where the visible interval turns
// or closes (found in closed form: a polygon's corners, where the outline meets the horizon,
// where a great circle touches a sphere, a tube's end or a disc's rim, a tube's joins), each
// piece mapped by phi = a + (b - a) u^2 (3 - 2 u) so that a square-root end is smooth, then
// adaptive Gauss-Kronrod (7, 15). Own error: quality 1 against 4 (tests/test_area_reference.cpp);
// the slow check below (tests/test_light_reference_fast.cpp).
#pragma once
#include <glm/glm.hpp>

#include "scene/lights.h"

namespace shadelab {

// Per unit emission. axis (r): unit, above the horizon of n (else n is used); width (rad): the first
// radial piece, the integrand's finest scale about r. quality: 1 the default, 4 for the own error.
// A light of no size (lightHasNoSize) gives 0 without a node.
glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          LightIntegrand f, const void* ctx);
// The same with its radial rule made once by the caller (making one costs about as much as a
// pixel's integrals): polarRadialRule(quality).
glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          const GaussLegendre& radial, LightIntegrand f, const void* ctx);
GaussLegendre polarRadialRule(int quality);
// f at many directions at once (f(omega_i), i < count; components apart so that it can run in
// SIMD lanes): the same integrand as a LightIntegrand, given beside it.
using LightIntegrandMany = void (*)(const double* x, const double* y, const double* z, int count, const void* ctx, double* r,
                                    double* g, double* b);
glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          const GaussLegendre& radial, LightIntegrand f, LightIntegrandMany many, const void* ctx);

// The same integral as it was first made, the slow check of integrateAbout: azimuths by adaptive
// Gauss-Kronrod over the range with no cuts (it refines about each kink, down to 1/1024 of the
// range), rho in rho, and the tube's arcs found by marching its drawn shape (float; its ends
// bisected) rather than in closed form.
glm::dvec3 integrateAboutSlow(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                              LightIntegrand f, const void* ctx);

}  // namespace shadelab
