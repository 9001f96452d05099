// SH coefficients fitted to samples by weighted least squares (sh/sh.h's basis).
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "sh/sh.h"

namespace shadelab::sh {

// Least squares (the seed's "SH solutions"): minimise sum_k w_k |B c - b|^2 with B_ki = Y_i(d_k)
// the matrix of basis functions and b the matrix of observed values; normal equations solved
// by Cholesky in double. Throws Error when the samples cannot determine the coefficients.
Coeffs fitLeastSquares(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& values,
                       const std::vector<double>& weights, int order);

}  // namespace shadelab::sh
