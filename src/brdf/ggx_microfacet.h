// GGX (Trowbridge-Reitz) microfacet specular: the one GGX of the lab, used by the lit techniques,
// the LTC fit, the split-sum prefilter and the references. Header-only templates, instantiated in
// float (the twins) and double (the fits and references). GLSL twin: glsl/brdf/ggx_microfacet.glsl (same names).
//
// Conventions (core/conventions.h): n, v, l unit and pointing away from the surface; h = (v + l)/|v + l|.
// alpha = roughness^2 (Burley 2012, the perceptual roughness the parameters expose).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>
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

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guesses).
// (scene/lights.h has the same rule for the light references; brdf sits below scene.)
inline void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0), w.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(conv::kPiD * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1, p1 = p2;
      }
      const double pn = n == 1 ? z : p1, pm = n == 1 ? 1.0 : p0;
      dp = n * (z * pn - pm) / (z * z - 1.0);
      const double dz = pn / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = z, w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

// The split sum's second factor (Karis 2013, "Real Shading in Unreal Engine 4", eq. 8): with
// Fc = (1 - v.h)^5, A = int D V (1 - Fc) (n.l) dl and B = int D V Fc (n.l) dl, so that
// int f_s (n.l) dl = F0 A + B under Schlick's F (F90 = 1). A + B is the directional albedo E_ss
// (F = 1). n = +z, v in the xz plane at n.v = nv.
// Quadrature over the half vector in the inverse transform of sampleHalfVector, where each point
// weighs f (n.l) / pdf(l) = 4 V (n.l) (v.h) / (n.h): u1 = 1 - t^2 keeps it bounded where h nears
// the horizon (1 / (n.h) grows as 1 / sqrt(1 - u1)). For each t the azimuths that reflect v above
// the horizon are one interval |phi| < phi0, n.l > 0 <=> cos phi > kappa = n.v (1 - 2 c^2) /
// (2 c sin_v sin_h), c = n.h; kappa falls through 1 (no azimuth) and -1 (all) as t grows, and
// the integral over phi has a square-root kink at both, so t is split there and each piece and
// phi take k Gauss-Legendre nodes. Measured against k = 512: under 1e-5 at k = 48 from
// n.v = 0.002 (tests/test_split_sum.cpp).
inline glm::dvec2 splitSumDfg(double nv, double alpha, int k = 48) {
  nv = std::clamp(nv, 1e-6, 1.0);
  const double sv = std::sqrt(1.0 - nv * nv), a2 = alpha * alpha;
  // The rule costs O(k^2) Newton steps a node: made once per thread and order.
  thread_local int cachedK = 0;
  thread_local std::vector<double> gx, gw;
  if (cachedK != k) gaussLegendre(k, gx, gw), cachedK = k;
  auto cosH = [&](double t) { return std::sqrt(std::max(t * t / (1.0 + (a2 - 1.0) * (1.0 - t * t)), 0.0)); };
  auto kappa = [&](double t) {
    const double c = cosH(t), s = std::sqrt(std::max(1.0 - c * c, 0.0)), den = 2.0 * c * sv * s;
    if (!(den > 0.0)) return c * c * 2.0 > 1.0 ? -2.0 : 2.0;
    return nv * (1.0 - 2.0 * c * c) / den;
  };
  // kappa decreases in t: the t where it crosses `level`.
  auto crossing = [&](double level) {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 80; ++it) {
      const double mid = 0.5 * (lo + hi);
      (kappa(mid) > level ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double t1 = crossing(1.0), t2 = crossing(-1.0);
  double a = 0.0, b = 0.0;
  for (auto [lo, hi] : {std::pair{t1, t2}, std::pair{t2, 1.0}}) {
    if (!(hi > lo)) continue;
    for (int i = 0; i < k; ++i) {
      const double t = 0.5 * (lo + hi) + 0.5 * (hi - lo) * gx[i], wt = 0.5 * (hi - lo) * gw[i];
      const double c = cosH(t), s = std::sqrt(std::max(1.0 - c * c, 0.0));
      if (!(c > 0.0)) continue;
      const double kp = kappa(t);
      if (kp >= 1.0) continue;
      const double phi0 = kp <= -1.0 ? conv::kPiD : std::acos(kp);
      double ra = 0.0, rb = 0.0;
      for (int j = 0; j < k; ++j) {
        const double phi = 0.5 * phi0 * (gx[j] + 1.0), cp = std::cos(phi);
        const double vh = sv * s * cp + nv * c, nl = 2.0 * vh * c - nv;
        if (!(nl > 0.0) || !(vh > 0.0)) continue;
        const double w = gw[j] * 4.0 * smithVisibility(nl, nv, alpha) * nl * vh / c;
        const double x = 1.0 - vh, fc = x * x * x * x * x;
        ra += (1.0 - fc) * w;
        rb += fc * w;
      }
      // du1 = 2t dt; du2 = dphi / 2 pi over phi in [-phi0, phi0]: 2 (phi0 / 2) / (2 pi) per unit weight.
      const double scale = 2.0 * t * wt * phi0 / (2.0 * conv::kPiD);
      a += ra * scale, b += rb * scale;
    }
  }
  return {a, b};
}

// Karis 2014, "Physically Based Shading on Mobile" (EnvBRDFApprox): an analytic fit of (A, B) in
// the perceptual roughness and n.v, the published constants.
template <class S>
glm::vec<2, S> karisDfgApprox(S roughness, S nv) {
  const glm::vec<4, S> c0(S(-1), S(-0.0275), S(-0.572), S(0.022)), c1(S(1), S(0.0425), S(1.04), S(-0.04));
  const glm::vec<4, S> r = roughness * c0 + c1;
  const S a004 = std::min(r.x * r.x, std::exp2(S(-9.28) * nv)) * r.x + r.y;
  return glm::vec<2, S>(S(-1.04), S(1.04)) * a004 + glm::vec<2, S>(r.z, r.w);
}

// Multiple-scattering energy compensation (Fdez-Aguera 2019, "A Multiple-Scattering Microfacet
// Model for Real-Time Image-based Lighting", JCGT 8(1), sec. 4; as three.js): from the split sum's
// (A, B), FssEss = F0 A + B, E_ms = 1 - (A + B), F_avg = F0 + (1 - F0) / 21 and
// FmsEms = E_ms FssEss F_avg / (1 - E_ms F_avg); the surface returns FssEss L_prefiltered + FmsEms E / pi
// (E the irradiance). A white furnace (L = 1, E = pi, F0 = 1) then returns exactly 1.
template <class V, class S>
V multiscatterWeight(V f0, S a, S b) {
  const V fssEss = f0 * a + V(b);
  const S ems = S(1) - (a + b);
  const V favg = f0 + (V(S(1)) - f0) / S(21);
  return ems * fssEss * favg / (V(S(1)) - ems * favg);
}

}  // namespace shadelab::ggx
