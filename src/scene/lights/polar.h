// The integral of f over the part of a drawn light seen from p above the horizon, in polar
// coordinates about a chosen direction: about a sharp BRDF lobe's peak (GGX at roughness 0.05,
// alpha = 0.0025, far narrower than the light: lighting/area_reference.h), or about a light's
// centre where no exact arc ranges are at hand (the tube's reference). Works for every kind
// with a drawn shape; a delta light gives its kind's integrate.
//
// Method: directions w(rho, phi) = cos(rho) r + sin(rho) (cos(phi) e1 + sin(phi) e2) about r,
// d omega = sin(rho) d rho d phi. Per azimuth the light's visible part is one interval of rho
// (a convex light seen from outside it, cut by the horizon, is a convex set of directions),
// in closed form where the kind has one (LightKindSpec::arc), else found by marching the kind's
// drawn shape (LightKindSpec::intersect, float: its ends good to
// ~1e-7 rad) and bisecting its ends; rho is integrated by Gauss-Legendre on pieces graded
// geometrically from width ([0, w], [w, 2w], [2w, 4w], ...), each smooth at its own scale.
// Azimuths: adaptive Gauss-Kronrod (7, 15) over all of them when r is inside the light's bounding
// cone, else over the cone's, so that the kinks where the visible interval's ends turn (corners,
// the horizon's cut, a lobe at the light's edge) are refined. Own error: quality 1 against 4
// (tests/test_area_reference.cpp).
#pragma once
#include <glm/glm.hpp>

#include "scene/lights.h"

namespace shadelab {

// Per unit emission. axis (r): unit, above the horizon of n (else n is used); width (rad): the first
// radial piece, the integrand's finest scale about r. quality: 1 the default, 4 for the own error.
// A light of no size (lightHasNoSize) gives 0 without a node.
glm::dvec3 integrateAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, int quality,
                          LightIntegrand f, const void* ctx);

}  // namespace shadelab
