// Spherical Gaussians: a few lobes fitted to the radiance, irradiance by a fitted SG x cosine
// integral. GLSL twin: glsl/irradiance/spherical_gaussians.glsl.
#include <algorithm>
#include <cmath>

#include <eigen3/Eigen/Dense>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "mapping/equirect.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::spherical_gaussians {

// Wang et al. 2009, "All-frequency rendering of dynamic, spatially-varying reflectance" (SG
// lobes G(w) = mu e^(lambda (a.w - 1))); Neubelt & Pettineo 2015, "Advanced lighting R&D at Ready
// At Dawn" (fixed axes and sharpness, amplitudes by least squares); irradiance per lobe by
// Stephen Hill's fit of the normalised SG x clamped-cosine integral (Pettineo 2016, "SG Series"
// part 3), scaled by the lobe's exact integral 2 pi mu (1 - e^(-2 lambda)) / lambda. A constant
// term c beside the lobes: no sum of N lobes is constant, so without it a constant environment
// is not in the span and its irradiance comes back off pi L (0.7% at 9 lobes, up to 120% over
// the sharpnesses); with it a constant is fitted by c alone, and c's irradiance is exactly pi c
// (Ramamoorthi & Hanrahan 2001, A_0 = pi), as SH's band 0.
extern const char* const kFormula =
    "L(w) ~ c + sum_k mu_k e^(lambda (a_k.w - 1)), c = (1/4pi) int L, mu = argmin int |L - c - sum G|^2 (non-negative: (c, mu) >= 0 jointly); E(n) = pi c + sum_k 2 pi mu_k "
    "(1 - e^-2lambda)/lambda * (s y + b), s = 1 + 2e^-2lambda - 1/lambda, b = (e^-lambda - e^-2lambda)/lambda - e^-2lambda, "
    "y = (|x0| <= x1) ? (x0 + x1)^2 / x : saturate(a.n), x = sqrt(1 - s), x0 = 0.36 a.n, x1 = x / 1.44";

// The lobes' axes: a Fibonacci lattice of N (irradiance::sphereDirections, the shader's formula).
// Sharpness: lambda = max(N / 5, 1.2), each lobe at half its peak on the rim of a cap of about
// 1.7 times its share of the sphere (4 pi / N): wide, since irradiance is smooth. Measured for
// least squares on city, studio and sunrise (lambda = c N, c from 0.08 to 1, N = 4, 9, 12): the
// lowest error at c ~ 0.2 for N >= 9 and at lambda ~ 1.2 for N = 4; N ln2 / 2 (c = 0.35) is
// 1.2 to 1.7 times worse at 9 lobes, and below lambda ~ 1 Hill's fit breaks (4 lobes, c = 0.16:
// 77% on city). Non-negative amplitudes cannot cancel, so they want sharper lobes: lambda =
// 0.6 N (lowest at c ~ 0.6 on city and studio, 0.8 on sunrise; at c = 0.2 they are 2 to 4 times
// worse). A sharpness given (> 0) overrides the rule.
float lobeSharpness(int lobes, float given, bool nonNegative) {
  if (given > 0.0f) return given;
  return nonNegative ? 0.6f * float(lobes) : std::max(float(lobes) / 5.0f, 1.2f);
}

// The `solve` choice (GLSL: SOLVE_* of technique/choices.glsl): whether the amplitudes are non-negative.
bool nonNegativeSolve(const ParamValues& p) {
  return p.choiceAs<bool>("solve", {{"least-squares", false}, {"non-negative", true}});
}

// Lawson & Hanson 1974 (NNLS) on the normal equations g x = b: the active set grows by the
// most violated gradient component, each subproblem solved by Cholesky on the free set.
Eigen::VectorXd nonNegative(const Eigen::MatrixXd& g, const Eigen::VectorXd& b) {
  const int n = int(b.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> free(n, false);
  for (int outer = 0; outer < 4 * n; ++outer) {
    const Eigen::VectorXd grad = b - g * x;
    int j = -1;
    for (int i = 0; i < n; ++i)
      if (!free[i] && grad(i) > 1e-12 * (1.0 + std::abs(b(i))) && (j < 0 || grad(i) > grad(j))) j = i;
    if (j < 0) break;
    free[j] = true;
    for (int inner = 0; inner < 4 * n; ++inner) {
      std::vector<int> f;
      for (int i = 0; i < n; ++i)
        if (free[i]) f.push_back(i);
      Eigen::MatrixXd gf(f.size(), f.size());
      Eigen::VectorXd bf(f.size());
      for (size_t r = 0; r < f.size(); ++r) {
        bf(r) = b(f[r]);
        for (size_t c = 0; c < f.size(); ++c) gf(r, c) = g(f[r], f[c]);
      }
      const Eigen::VectorXd z = gf.llt().solve(bf);
      if (z.minCoeff() > 0) {
        x.setZero();
        for (size_t r = 0; r < f.size(); ++r) x(f[r]) = z(r);
        break;
      }
      double alpha = 1.0;  // step towards z until the first free value reaches 0
      for (size_t r = 0; r < f.size(); ++r)
        if (z(r) <= 0) alpha = std::min(alpha, x(f[r]) / (x(f[r]) - z(r)));
      for (size_t r = 0; r < f.size(); ++r) {
        x(f[r]) += alpha * (z(r) - x(f[r]));
        if (x(f[r]) <= 1e-15) x(f[r]) = 0, free[f[r]] = false;
      }
    }
  }
  return x;
}

// Least squares over the sphere in the basis (G_1 .. G_N, 1): the lobes' Gram matrix in closed
// form, int G_j G_k = 4 pi e^(-2 lambda) sinh(|lambda (a_j + a_k)|) / |lambda (a_j + a_k)|; the
// moments int L G_k and int L summed over every texel with its exact solid angle, in world axes,
// and the constant's row (int G_k, int 1) by the same sums, so that a constant map's moments are
// L times that row. Least squares fits the constant first, c = L's mean, and the lobes to
// L - c (a constant leaves nothing for them; fitted jointly instead, the lobes lose
// irradiance accuracy: measured 12.3% against 9.4% on studio, 39% against 31% on sunrise).
// Non-negative: the residual L - mean is negative somewhere, so c is one more amplitude >= 0
// of the joint solve, which for a constant map is (0, L) (24.8% on studio, 26.4% without c).
Precomputed precompute(const Environment& env, const ParamValues& p) {
  const int n = p.integer("lobes");
  const double lambda = lobeSharpness(n, float(p.real("sharpness")), nonNegativeSolve(p));
  const std::vector<glm::vec3> axes = irradiance::sphereDirections(n);
  Eigen::MatrixXd g(n + 1, n + 1);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) {
      const double d = lambda * glm::length(glm::dvec3(axes[j]) + glm::dvec3(axes[k]));
      g(j, k) = 4.0 * conv::kPiD * (d < 1e-8 ? std::exp(-2.0 * lambda) : (std::exp(d - 2.0 * lambda) - std::exp(-d - 2.0 * lambda)) / (2.0 * d));
    }
  const Image& img = env.map.levels[0];
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  Eigen::MatrixXd moments = Eigen::MatrixXd::Zero(n + 1, 3);
  Eigen::VectorXd constantRow = Eigen::VectorXd::Zero(n + 1);
#pragma omp parallel
  {
    Eigen::MatrixXd local = Eigen::MatrixXd::Zero(n + 1, 3);
    Eigen::VectorXd localRow = Eigen::VectorXd::Zero(n + 1);
#pragma omp for schedule(static)
    for (int j = 0; j < img.height; ++j) {
      const double dw = mapping::equirectTexelSolidAngle(j, img.width, img.height);
      for (int i = 0; i < img.width; ++i) {
        const glm::vec3 w = worldFromMap * mapping::equirectUvToDir({(i + 0.5f) / img.width, (j + 0.5f) / img.height});
        const glm::dvec3 l = glm::dvec3(img.at(i, j)) * dw;
        for (int k = 0; k < n; ++k) {
          const double gk = std::exp(lambda * (double(glm::dot(axes[k], w)) - 1.0));
          for (int c = 0; c < 3; ++c) local(k, c) += gk * l[c];
          localRow(k) += gk * dw;
        }
        for (int c = 0; c < 3; ++c) local(n, c) += l[c];
        localRow(n) += dw;
      }
    }
#pragma omp critical
    moments += local, constantRow += localRow;
  }
  g.row(n) = constantRow.transpose();
  g.col(n) = constantRow;
  Precomputed pre;
  auto& mu = pre.vec3Arrays["u_sgAmplitude"];
  mu.assign(n, glm::vec3(0.0f));
  glm::vec3& ambient = pre.vec3s["u_sgConstant"];
  const bool nonNeg = nonNegativeSolve(p);
  const auto llt = g.topLeftCorner(n, n).llt();
  for (int c = 0; c < 3; ++c) {
    if (nonNeg) {
      const Eigen::VectorXd x = nonNegative(g, moments.col(c));
      for (int k = 0; k < n; ++k) mu[k][c] = float(x(k));
      ambient[c] = float(x(n));
    } else {
      const double mean = moments(n, c) / constantRow(n);
      const Eigen::VectorXd x = llt.solve(moments.col(c).head(n) - mean * constantRow.head(n));
      for (int k = 0; k < n; ++k) mu[k][c] = float(x(k));
      ambient[c] = float(mean);
    }
  }
  return pre;
}

// Hill's fit (Pettineo 2016): the irradiance of a unit-integral SG of sharpness lambda at
// cosine t = a.n between its axis and the normal.
float sgCosineFit(float lambda, float t) {
  const float eml = std::exp(-lambda), em2l = eml * eml, rl = 1.0f / lambda;
  const float s = 1.0f + 2.0f * em2l - rl, b = (eml - em2l) * rl - em2l;
  const float x = std::sqrt(std::max(1.0f - s, 0.0f)), x0 = 0.36f * t, x1 = x / 1.44f;
  const float y = std::abs(x0) <= x1 ? (x0 + x1) * (x0 + x1) / x : std::clamp(t, 0.0f, 1.0f);
  return s * y + b;
}

glm::vec3 sgIrradiance(glm::vec3 constant, const std::vector<glm::vec3>& mu, const std::vector<glm::vec3>& axes, float lambda, glm::vec3 n) {
  const int count = int(mu.size());
  const float integral = 2.0f * conv::kPi * (1.0f - std::exp(-2.0f * lambda)) / lambda;
  glm::vec3 e = conv::kPi * constant;
  for (int k = 0; k < count; ++k) e += mu[k] * (integral * sgCosineFit(lambda, glm::dot(axes[k], n)));
  return e;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<glm::vec3> mu = in.pre.vec3Array("u_sgAmplitude");
  const glm::vec3 constant = in.pre.vec3("u_sgConstant");
  const float lambda = lobeSharpness(in.params.integer("lobes"), float(in.params.real("sharpness")), nonNegativeSolve(in.params));
  const std::vector<glm::vec3> axes = irradiance::sphereDirections(int(mu.size()));
  return [=](const Surface& s) { return sgIrradiance(constant, mu, axes, lambda, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "spherical-gaussians",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Spherical Gaussians fitted to the radiance (Wang et al. 2009; Neubelt & Pettineo 2015), irradiance by Hill's SG x cosine fit, and a constant term; 30 floats at 9 lobes (3 a lobe, 3 the constant)",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::integer("lobes", 9, 4, 12, "", "N lobes on a Fibonacci lattice").sweeping({4, 6, 8, 10, 12}),
                 P::choice("solve", {"least-squares", "non-negative"}, 0, "amplitudes: least squares, or non-negative least squares (Lawson & Hanson: no lobe of negative light)").sweeping({1}),
                 P::real("sharpness", 0, 0, 100, "", "lambda of every lobe; 0: max(N / 5, 1.2) for least squares, 0.6 N for non-negative (each measured: the lowest error on the shipped maps)")},
      .precompute = precompute,
      .glsl = "irradiance/spherical_gaussians.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::spherical_gaussians
