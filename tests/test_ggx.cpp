// The one GGX (src/brdf/ggx_microfacet.h): normalisation of D, the visibility's symmetry and its known
// closed cases, Schlick's end points, and the sampler's density against D (n.h) / (4 v.h).
#include <doctest/doctest.h>

#include <random>

#include "brdf/ggx_microfacet.h"
#include "scene/lights.h"

using namespace shadelab;

namespace {
// Integral over the hemisphere of f(theta, phi) sin(theta), Gauss-Legendre in cos(theta) split
// at `split` (GGX's peak at small alpha needs the nodes near the pole) and in phi.
template <class F>
double hemisphere(F&& f, int n, double split) {
  const GaussLegendre rule(n);
  double acc = 0.0;
  for (auto [lo, hi] : {std::pair{0.0, split}, std::pair{split, 1.0}})
    for (int i = 0; i < n; ++i) {
      const double c = 0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.x[i];
      for (int j = 0; j < n; ++j) {
        const double phi = conv::kPiD * (1.0 + rule.x[j]);
        acc += f(c, phi) * 0.5 * (hi - lo) * rule.w[i] * conv::kPiD * rule.w[j];
      }
    }
  return acc;
}
}  // namespace

TEST_CASE("ggx: D is normalised (integral of D (n.h) over h is 1) from alpha 0.01 to 1") {
  for (double alpha : {0.01, 0.05, 0.2, 0.5, 1.0}) {
    CAPTURE(alpha);
    // GGX's mass sits within cos(theta) > 1 - ~alpha^2: split the cos(theta) range there.
    const double split = std::max(0.0, 1.0 - 20.0 * alpha * alpha);
    const double integral = hemisphere([&](double c, double) { return ggx::ggxD(c, alpha) * c; }, 200, split);
    CHECK(integral == doctest::Approx(1.0).epsilon(1e-6));
  }
  CHECK(ggx::ggxD(0.3, 1.0) == doctest::Approx(1.0 / conv::kPiD).epsilon(1e-14));  // alpha = 1: uniform D = 1/pi
  CHECK(ggx::ggxD(-0.1, 0.5) == 0.0);
}

TEST_CASE("ggx: the height-correlated visibility is symmetric - 1/(4 n.l n.v) as alpha -> 0 - 0 below the horizon") {
  CHECK(ggx::smithVisibility(0.3, 0.8, 0.4) == doctest::Approx(ggx::smithVisibility(0.8, 0.3, 0.4)).epsilon(1e-15));
  // alpha -> 0: no shadowing, G2 = 1, V = 1 / (4 n.l n.v).
  CHECK(ggx::smithVisibility(0.3, 0.8, 1e-9) == doctest::Approx(1.0 / (4 * 0.3 * 0.8)).epsilon(1e-9));
  // alpha = 1: V = 0.5 / (n.l + n.v).
  CHECK(ggx::smithVisibility(0.3, 0.8, 1.0) == doctest::Approx(0.5 / 1.1).epsilon(1e-14));
  CHECK(ggx::smithVisibility(0.0, 0.8, 0.5) == 0.0);
  CHECK(ggx::smithVisibility(0.5, -0.1, 0.5) == 0.0);
}

TEST_CASE("ggx: Schlick's Fresnel is F0 at normal incidence and 1 at grazing") {
  const glm::dvec3 f0(0.04, 0.5, 1.0);
  CHECK(glm::length(ggx::fresnelSchlick(f0, 1.0) - f0) < 1e-15);
  CHECK(glm::length(ggx::fresnelSchlick(f0, 0.0) - glm::dvec3(1.0)) < 1e-15);
}

TEST_CASE("ggx: directional albedo with F = 1 is at most 1 and falls with roughness (single scattering)") {
  const glm::dvec3 n(0, 0, 1);
  double previous = 1.0;
  for (double alpha : {0.05, 0.25, 0.5, 1.0}) {
    const double mu = 0.7;
    const glm::dvec3 v(std::sqrt(1 - mu * mu), 0, mu);
    const double split = std::max(0.0, 1.0 - 40.0 * alpha * alpha);
    // Over l: the lobe about the reflected direction (cos 0.7 from n); integrate f cos with fine nodes.
    const double albedo = hemisphere(
        [&](double c, double phi) {
          const double s = std::sqrt(std::max(1 - c * c, 0.0));
          // Rotate the integration pole onto the mirror direction r = (-v.x, 0, v.z) (a rotation by
          // -2 theta_v about y keeps the measure), so the peak sits at the split.
          const double th = -std::acos(mu);
          const glm::dvec3 local(s * std::cos(phi), s * std::sin(phi), c);
          const glm::dvec3 l(std::cos(th) * local.x + std::sin(th) * local.z, local.y, -std::sin(th) * local.x + std::cos(th) * local.z);
          const double nl = l.z;
          return nl > 0 ? ggx::ggxSpecular(n, v, l, glm::dvec3(1.0), alpha).x * nl : 0.0;
        },
        400, split);
    CAPTURE(alpha);
    CAPTURE(albedo);
    CHECK(albedo <= 1.0 + 1e-4);
    CHECK(albedo <= previous + 1e-4);
    CHECK(albedo > 0.3);
    previous = albedo;
  }
}

TEST_CASE("ggx: sampled half vectors have the density D (n.h) / (4 v.h) over l: an estimator of a known integral") {
  // E[f cos / pdf] over sampled l is the directional albedo; compared with the same quantity from
  // the density itself: E[1] = integral of pdf over the hemisphere of l, minus what falls below it.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double alpha = 0.3, mu = 0.6;
  const glm::dvec3 v(std::sqrt(1 - mu * mu), 0, mu);
  double sum = 0.0, sum2 = 0.0;
  const int N = 400000;
  for (int i = 0; i < N; ++i) {
    const glm::dvec3 h = ggx::sampleHalfVector(u(rng), u(rng), alpha);
    const double vh = glm::dot(v, h);
    const glm::dvec3 l = 2.0 * vh * h - v;
    double x = 0.0;
    if (l.z > 0 && vh > 0) x = ggx::ggxSpecular(glm::dvec3(0, 0, 1), v, l, glm::dvec3(1.0), alpha).x * l.z / ggx::reflectedPdf(h.z, vh, alpha);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / N, se = std::sqrt((sum2 / N - mean * mean) / N);
  // The same albedo by quadrature over l (as above, coarse enough at alpha 0.3).
  const double quad = hemisphere(
      [&](double c, double phi) {
        const double s = std::sqrt(std::max(1 - c * c, 0.0));
        const glm::dvec3 l(s * std::cos(phi), s * std::sin(phi), c);
        return ggx::ggxSpecular(glm::dvec3(0, 0, 1), v, l, glm::dvec3(1.0), alpha).x * c;
      },
      300, 0.5);
  CAPTURE(mean);
  CAPTURE(se);
  CAPTURE(quad);
  CHECK(std::abs(mean - quad) < 4 * se + 1e-6);
}
