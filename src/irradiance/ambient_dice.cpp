// Ambient Dice: irradiance at the icosahedron's twelve vertices. GLSL twin: glsl/irradiance/ambient_dice.glsl.
#include <cmath>

#include <eigen3/Eigen/Dense>
#include <glm/glm.hpp>

#include "core/conventions.h"
#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::ambient_dice {

// Iwanicki & Sloan, "Ambient Dice", EGSR 2017 (experimental ideas): the ambient cube's six axes
// become the icosahedron's six vertex axes a_i, each with a colour for either side, blended by
// w(t) = 0.7 t^2/2 + 0.3 (5/6) t^4, whose sum over the six axes is 1 at every n (sum (n.a_i)^2 = 2,
// sum (n.a_i)^4 = 6/5 for the icosahedron); the twelve colours fitted to E by least squares.
extern const char* const kFormula =
    "E(n) = sum_i w(n.a_i) C[i, sign(n.a_i)], w(t) = 0.35 t^2 + 0.25 t^4, a_i the icosahedron's 6 vertex axes, "
    "C = argmin int |E - sum w C|^2";

// The six axes, one vertex up (+Y), five at elevation atan(1/2) around it, at azimuth 2 pi k / 5
// from +X towards +Z.
glm::vec3 diceAxis(int i) {
  if (i == 0) return {0, 1, 0};
  const float phi = 2.0f * conv::kPi * float(i - 1) / 5.0f;
  const float c = 2.0f / std::sqrt(5.0f), y = 1.0f / std::sqrt(5.0f);
  return {c * std::cos(phi), y, c * std::sin(phi)};
}

float diceWeight(float t) {
  const float t2 = t * t;
  return 0.35f * t2 + 0.25f * t2 * t2;
}

// The twelve basis functions at n: slot 2i for the side n.a_i >= 0, 2i + 1 for the other.
void diceBasis(glm::vec3 n, float* b) {
  for (int i = 0; i < 6; ++i) {
    const float t = glm::dot(n, diceAxis(i));
    b[2 * i] = t >= 0.0f ? diceWeight(t) : 0.0f;
    b[2 * i + 1] = t >= 0.0f ? 0.0f : diceWeight(t);
  }
}

// Least squares on 4096 Fibonacci normals against the SH-16 irradiance (irradiance::shIrradiance:
// within ~1e-3 of brute force, far below the basis's own error): the normal equations, 12 x 12.
Precomputed precompute(const Environment& env, const ParamValues&) {
  const std::vector<glm::vec3> dirs = irradiance::sphereDirections(4096);
  const std::vector<glm::dvec3> e = irradiance::shIrradiance(env, 16, dirs);
  Eigen::Matrix<double, 12, 12> g = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 3> rhs = Eigen::Matrix<double, 12, 3>::Zero();
  for (size_t k = 0; k < dirs.size(); ++k) {
    float b[12];
    diceBasis(dirs[k], b);
    for (int i = 0; i < 12; ++i) {
      for (int c = 0; c < 3; ++c) rhs(i, c) += b[i] * e[k][c];
      for (int j = 0; j < 12; ++j) g(i, j) += double(b[i]) * b[j];
    }
  }
  const Eigen::Matrix<double, 12, 3> x = g.llt().solve(rhs);
  Precomputed pre;
  auto& c = pre.vec3Arrays["u_ambientDice"];
  for (int i = 0; i < 12; ++i) c.emplace_back(float(x(i, 0)), float(x(i, 1)), float(x(i, 2)));
  return pre;
}

glm::vec3 ambientDice(const std::vector<glm::vec3>& c, glm::vec3 n) {
  glm::vec3 e(0.0f);
  for (int i = 0; i < 6; ++i) {
    const float t = glm::dot(n, diceAxis(i));
    e += diceWeight(t) * c[t >= 0.0f ? 2 * i : 2 * i + 1];
  }
  return e;
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const std::vector<glm::vec3> c = in.pre.vec3Array("u_ambientDice");
  return [=](const Surface& s) { return ambientDice(c, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "ambient-dice",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Ambient Dice (Iwanicki & Sloan, EGSR 2017): a colour either side of the icosahedron's six vertex axes, fitted by least squares; 36 floats",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {},
      .precompute = precompute,
      .glsl = "irradiance/ambient_dice.glsl",
      .cpu = cpuTwin,
      .tolerance = kAnalyticTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::ambient_dice
