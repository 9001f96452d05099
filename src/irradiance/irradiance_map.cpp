// Irradiance map: E precomputed over a lat-long grid of normals, looked up by the normal.
// GLSL twin: glsl/irradiance/irradiance_map.glsl.
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "mapping/equirect.h"
#include "sh/sh.h"
#include "technique/technique.h"

namespace shadelab::twin::irradiance_map {

// Miller & Hoffman 1984; Greene 1986; RTR 4th ed. §10.6.1.
extern const char* const kFormula =
    "E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per normal, bilinear lookup at level 0";

// The fast path's SH order: A_l falls as l^-2.5, so 16 bands leave < 0.5% rel RMSE on the lab's
// maps (bench/irradiance_bench.cpp measures it).
constexpr int kFastOrder = 16;

// Row j holds polar angle theta = j pi / (h - 1), so the first and last rows sit on the poles
// (one value each: no seam in E there); columns are the environment's.
glm::vec3 mapNormal(int i, int j, int w, int h) {
  return equirect::equirectUvToDir({(i + 0.5f) / w, float(j) / float(h - 1)});
}
// The texture coordinate of a normal: the environment's, with v moved onto those rows.
glm::vec2 mapUv(glm::vec3 dMap, int h) {
  const glm::vec2 uv = equirect::equirectDirToUv(dMap);
  return {uv.x, (uv.y * float(h - 1) + 0.5f) / float(h)};
}

// Fast: project to SH, convolve with A_l, evaluate at each map texel (Ramamoorthi & Hanrahan
// 2001). Slow: brute force at each map texel (irradiance/ground_truth.h).
Image irradianceMapImage(const Environment& env, int height, bool fast) {
  const int w = 2 * height, h = height;
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  std::vector<glm::vec3> normals;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) normals.push_back(worldFromMap * mapNormal(i, j, w, h));
  std::vector<glm::dvec3> e(normals.size());
  if (fast) {
    const sh::Coeffs c = sh::irradianceCoeffs(sh::project(env.map.levels[0], kFastOrder, worldFromMap), sh::Window::None);
#pragma omp parallel for
    for (size_t k = 0; k < normals.size(); ++k) e[k] = sh::evaluate(c, normals[k]);
  } else {
    e = irradiance::GroundTruth(env).irradiance(normals);
  }
  Image img(w, h);
  for (size_t k = 0; k < e.size(); ++k) img.pixels[k] = glm::vec3(e[k]);
  return img;
}

Precomputed precompute(const Environment& env, const ParamValues& p) {
  Precomputed pre;
  pre.textures["u_irradianceMap"] =
      Texture2D::fromImage(irradianceMapImage(env, p.integer("height"), p.flag("fast")), Wrap::Repeat, Wrap::ClampToEdge, false);
  return pre;
}

glm::vec3 irradianceMap(const Texture2D& map, const glm::mat3& envFromWorld, glm::vec3 n) {
  return map.sampleLod(mapUv(envFromWorld * n, map.height()), 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* map = &in.pre.textures.at("u_irradianceMap");
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  return [=](const Surface& s) { return irradianceMap(*map, envFromWorld, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env); }

}  // namespace shadelab::twin::irradiance_map
