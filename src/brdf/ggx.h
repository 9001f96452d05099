// GGX (Trowbridge-Reitz) microfacet specular: the one GGX of the lab, used by the lit techniques,
// the LTC fit, the split-sum prefilter and the references. Header-only templates, instantiated in
// float (the twins) and double (the fits and references). GLSL twin: glsl/brdf/ggx.glsl (same names).
//
// Conventions (core/conventions.h): n, v, l unit and pointing away from the surface; h = (v + l)/|v + l|.
// alpha = roughness^2 (Burley 2012, the perceptual roughness the parameters expose).
#pragma once
#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "core/conventions.h"

namespace shadelab::ggx {

template <class S>
S alphaFromRoughness(S roughness) {
  return roughness * roughness;
}

// Walter et al. 2007, eq. 33 (Trowbridge & Reitz 1975): D(h) = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2),
// normalised so that the integral of D(h) (n.h) over the hemisphere of h is 1.
template <class S>
S ggxD(S nh, S alpha) {
  if (!(nh > S(0))) return S(0);
  const S a2 = alpha * alpha, t = nh * nh * (a2 - S(1)) + S(1);
  return a2 / (S(conv::kPiD) * t * t);
}

// The same D from n.h and sin^2 theta_h = |n x h|^2: t = sin^2 + a^2 (n.h)^2 without the cancellation
// of 1 - (n.h)^2 in float, where a sharp lobe's peak (t ~ a^2 = 6e-6 at r = 0.05) lies within a few
// ulps of n.h = 1.
template <class S>
S ggxDFromSin2(S nh, S sin2, S alpha) {
  if (!(nh > S(0))) return S(0);
  const S a2 = alpha * alpha, t = sin2 + a2 * nh * nh;
  return a2 / (S(conv::kPiD) * t * t);
}

// Height-correlated Smith visibility V = G2 / (4 n.l n.v) (Heitz 2014, eq. 99; in the form of
// Filament's docs, "Specular G"): V = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)).
template <class S>
S smithVisibility(S nl, S nv, S alpha) {
  if (!(nl > S(0)) || !(nv > S(0))) return S(0);
  const S a2 = alpha * alpha;
  const S gv = nl * std::sqrt(nv * nv * (S(1) - a2) + a2), gl = nv * std::sqrt(nl * nl * (S(1) - a2) + a2);
  return S(0.5) / (gv + gl);
}

// Schlick 1994: F = F0 + (1 - F0)(1 - v.h)^5, per channel.
template <class V, class S>
V fresnelSchlick(V f0, S vh) {
  const S x = std::clamp(S(1) - vh, S(0), S(1)), x2 = x * x;
  return f0 + (V(S(1)) - f0) * (x2 * x2 * x);
}

// The specular BRDF f_s(v, l) = D(h) V(l, v) F(v.h) (without the cosine n.l); 0 below either horizon.
template <class V, class S>
V ggxSpecular(V n, V v, V l, V f0, S alpha) {
  const S nl = glm::dot(n, l), nv = glm::dot(n, v);
  if (!(nl > S(0)) || !(nv > S(0))) return V(S(0));
  const V hv = v + l;
  const S len = glm::length(hv);
  if (!(len > S(1e-12))) return V(S(0));  // l = -v: no half vector (and n.l, n.v cannot both be > 0)
  const V h = hv / len, c = glm::cross(n, h);
  return ggxDFromSin2(glm::dot(n, h), glm::dot(c, c), alpha) * smithVisibility(nl, nv, alpha) * fresnelSchlick(f0, glm::dot(v, h));
}

// A half vector drawn from D(h) (n.h) in the frame where n = +z (Walter et al. 2007, eq. 35-36):
// cos^2 theta_h = (1 - u1) / (1 + (a^2 - 1) u1), phi = 2 pi u2. Its density over h is D(h) (n.h); over
// the reflected l = 2 (v.h) h - v it is D(h) (n.h) / (4 v.h).
inline glm::dvec3 sampleHalfVector(double u1, double u2, double alpha) {
  const double a2 = alpha * alpha;
  const double c2 = (1.0 - u1) / (1.0 + (a2 - 1.0) * u1), c = std::sqrt(std::max(c2, 0.0));
  const double s = std::sqrt(std::max(1.0 - c2, 0.0)), phi = 2.0 * conv::kPiD * u2;
  return {s * std::cos(phi), s * std::sin(phi), c};
}

// The density of sampleHalfVector's reflected direction l (given v, both in n's frame), per steradian.
inline double reflectedPdf(double nh, double vh, double alpha) {
  return vh > 0.0 ? ggxD(nh, alpha) * nh / (4.0 * vh) : 0.0;
}

}  // namespace shadelab::ggx
