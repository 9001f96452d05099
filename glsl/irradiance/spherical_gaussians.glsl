// Spherical Gaussians: lobes fitted to the radiance, irradiance by a fitted SG x cosine integral.
// C++ twin: src/irradiance/spherical_gaussians.cpp. Wang et al. 2009; Neubelt & Pettineo 2015; Hill's
// fit (Pettineo 2016, "SG Series" part 3) scaled by the lobe's exact integral; a constant term c
// beside the lobes, so that a constant environment returns pi L exactly:
//   L(w) ~ c + sum_k mu_k e^(lambda (a_k.w - 1)), c = (1/4pi) int L, mu = argmin int |L - c - sum G|^2
//   (non-negative: (c, mu) >= 0 jointly); E(n) = pi c + sum_k 2 pi mu_k (1 - e^-2lambda)/lambda
//   * (s y + b), s = 1 + 2e^-2lambda - 1/lambda, b = (e^-lambda - e^-2lambda)/lambda - e^-2lambda,
//   y = (|x0| <= x1) ? (x0 + x1)^2 / x : saturate(a.n), x = sqrt(1 - s), x0 = 0.36 a.n, x1 = x / 1.44
uniform int u_lobes;              // N, 4..12
uniform int u_solve;              // SOLVE_LEAST_SQUARES or SOLVE_NON_NEGATIVE (solved on the CPU; sets the default sharpness)
uniform float u_sharpness;        // lambda; 0: the rule below
uniform vec3 u_sgAmplitude[12];   // mu_k (precomputed)
uniform vec3 u_sgConstant;        // c (precomputed)

// Axis k of N: the Fibonacci lattice of irradiance::sphereDirections.
vec3 lobeAxis(int k, int count) {
  float y = 1.0 - (float(k) + 0.5) * 2.0 / float(count);
  float r = sqrt(max(0.0, 1.0 - y * y));
  float phi = PI * (3.0 - sqrt(5.0)) * float(k);
  return vec3(r * cos(phi), y, r * sin(phi));
}

// lambda = max(N / 5, 1.2) for least squares, 0.6 N for non-negative amplitudes (measured:
// spherical_gaussians.cpp).
float lobeSharpness(int count) {
  if (u_sharpness > 0.0) return u_sharpness;
  return u_solve == SOLVE_NON_NEGATIVE ? 0.6 * float(count) : max(float(count) / 5.0, 1.2);
}

float sgCosineFit(float lambda, float t) {
  float eml = exp(-lambda), em2l = eml * eml, rl = 1.0 / lambda;
  float s = 1.0 + 2.0 * em2l - rl, b = (eml - em2l) * rl - em2l;
  float x = sqrt(max(1.0 - s, 0.0)), x0 = 0.36 * t, x1 = x / 1.44;
  float y = abs(x0) <= x1 ? (x0 + x1) * (x0 + x1) / x : clamp(t, 0.0, 1.0);
  return s * y + b;
}

vec3 sgIrradiance(vec3 n, int count) {
  float lambda = lobeSharpness(count);
  float integral = 2.0 * PI * (1.0 - exp(-2.0 * lambda)) / lambda;
  vec3 e = PI * u_sgConstant;
  for (int k = 0; k < count; ++k) e += u_sgAmplitude[k] * (integral * sgCosineFit(lambda, dot(lobeAxis(k, count), n)));
  return e;
}

vec3 shade(Surface s) { return sgIrradiance(s.normal, u_lobes); }
