// Irradiance cube: E precomputed for the normal through each texel of a 6 x n^2 cube, looked up
// by the normal with seamless cube filtering; beside the lat-long irradiance map, the same
// quantity in the layout a GPU filters across without a seam or pole.
// GLSL twin: glsl/irradiance/irradiance_cube.glsl.
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "mapping/cubemap.h"
#include "technique/technique.h"
#include "technique/rows.h"

namespace shadelab::twin::irradiance_cube {

// Greene 1986 (cube environment maps); Miller & Hoffman 1984; RTR 4th ed. §10.6.1.
extern const char* const kFormula =
    "E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per cube texel centre (6 n^2), seamless bilinear lookup";

enum Method { kBruteForce = 0, kSh = 1 };

// The normal through texel (i, j) of face f, in the environment map's frame.
glm::vec3 cubeNormal(int f, int i, int j, int n) {
  return glm::normalize(cubeFaceToDir(f, 2.0f * (i + 0.5f) / n - 1.0f, 2.0f * (j + 0.5f) / n - 1.0f));
}

// kBruteForce: every source texel at each cube texel (irradiance/ground_truth.h). kSh: project
// to SH, convolve with A_l, evaluate at each texel (Ramamoorthi & Hanrahan 2001).
CubeTexture irradianceCube(const Environment& env, int n, int method, int order) {
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  std::vector<glm::vec3> normals;  // world directions, face by face, rows top down
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) normals.push_back(worldFromMap * cubeNormal(f, i, j, n));
  std::vector<glm::dvec3> e(normals.size());
  if (method == kSh) {
    e = irradiance::shIrradiance(env, order, normals);
  } else {
    e = irradiance::GroundTruth(env).irradiance(normals);
  }
  CubeTexture out;
  out.faces.resize(6);
  for (int f = 0; f < 6; ++f) {
    Image img(n, n);
    for (size_t k = 0; k < img.pixels.size(); ++k) img.pixels[k] = glm::vec3(e[size_t(f) * n * n + k]);
    out.faces[f].wrapS = out.faces[f].wrapT = Wrap::ClampToEdge;
    out.faces[f].levels.push_back(std::move(img));
  }
  return out;
}

Precomputed precompute(const Environment& env, const ParamValues& p) {
  Precomputed pre;
  pre.cubes["u_irradianceCube"] = irradianceCube(env, p.integer("size"), p.integer("method"), p.integer("sh_order"));
  return pre;
}

glm::vec3 irradianceCubeLookup(const CubeTexture& c, const glm::mat3& envFromWorld, glm::vec3 n) {
  return c.sampleLod(envFromWorld * n, 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const CubeTexture* c = &in.pre.cube("u_irradianceCube");
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  return [=](const Surface& s) { return irradianceCubeLookup(*c, envFromWorld, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "irradiance-cube",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Irradiance cube (6 x n^2) of the environment, looked up by the normal with seamless filtering",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::integer("size", 16, 2, 256, "texels", "face side n (6 n^2 texels)").sweeping({4, 8, 32}),
                 P::integer("method", 1, 0, 1, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order"),
                 P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order")},
      .precompute = precompute,
      .glsl = "irradiance/irradiance_cube.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::irradiance_cube
