// Irradiance map: E precomputed over a lat-long grid of normals, looked up by the normal.
// GLSL twin: glsl/irradiance/irradiance_map.glsl.
#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "irradiance/ground_truth.h"
#include "mapping/equirect.h"
#include "technique/technique.h"
#include "core/conventions.h"
#include "technique/rows.h"

namespace shadelab::twin::irradiance_map {

// Miller & Hoffman 1984; Greene 1986; RTR 4th ed. §10.6.1.
extern const char* const kFormula =
    "E(n) = sum_texels L(w) max(0, n.w) dOmega, stored per normal, bilinear lookup at level 0";

// Row j holds polar angle theta = j pi / (h - 1), so the first and last rows sit on the poles
// (one value each: no seam in E there); columns are the environment's.
glm::vec3 mapNormal(int i, int j, int w, int h) {
  return mapping::equirectUvToDir({(i + 0.5f) / w, float(j) / float(h - 1)});
}
// The texture coordinate of a normal: the environment's, with v moved onto those rows.
glm::vec2 mapUv(glm::vec3 dMap, int h) {
  const glm::vec2 uv = mapping::equirectDirToUv(dMap);
  return {uv.x, (uv.y * float(h - 1) + 0.5f) / float(h)};
}

// The source reduced to about `height` rows by whole blocks, each block one point source: its
// flux sum L dOmega at its flux-weighted mean direction (so a sun keeps its place, not the
// block's centre; Debevec 2005 "median cut" places lights the same way).
irradiance::GroundTruth reducedSource(const Image& src, int height, const glm::mat3& worldFromMap) {
  const int f = std::max(1, src.height / std::max(height, 1)), w = (src.width + f - 1) / f, h = (src.height + f - 1) / f;
  std::vector<glm::vec3> dirs, flux;
  // Texel-centre directions (mapping/equirect.h) from per-column and per-row sines.
  std::vector<double> sinPhi(src.width), cosPhi(src.width);
  for (int a = 0; a < src.width; ++a) {
    const double phi = ((a + 0.5) / src.width - 0.5) * 2.0 * conv::kPiD;
    sinPhi[a] = std::sin(phi), cosPhi[a] = std::cos(phi);
  }
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      glm::dvec3 sum(0.0), centroid(0.0), centre(0.0);
      for (int b = j * f; b < std::min((j + 1) * f, src.height); ++b) {
        const double dw = mapping::equirectTexelSolidAngle(b, src.width, src.height);
        const double theta = (b + 0.5) / src.height * conv::kPiD, st = std::sin(theta), ct = std::cos(theta);
        for (int a = i * f; a < std::min((i + 1) * f, src.width); ++a) {
          const glm::dvec3 d(st * sinPhi[a], ct, -st * cosPhi[a]);
          const glm::dvec3 l = glm::dvec3(src.at(a, b)) * dw;
          sum += l, centroid += d * (l.r + l.g + l.b), centre += d * dw;
        }
      }
      const glm::dvec3 d = glm::length(centroid) > 0 ? centroid : centre;
      dirs.push_back(worldFromMap * glm::vec3(glm::normalize(d)));
      flux.emplace_back(sum);
    }
  return irradiance::GroundTruth(dirs, flux);
}

enum Method { kBruteForce = 0, kSh = 1, kDownsampled = 2 };

// kSh: project to SH, convolve with A_l, evaluate at each map texel (Ramamoorthi & Hanrahan
// 2001). kBruteForce: every source texel at each map texel (irradiance/ground_truth.h).
// kDownsampled: the same brute force over a source reduced to source_height rows.
Image irradianceMapImage(const Environment& env, int height, int method, int order, int sourceHeight) {
  const int w = 2 * height, h = height;
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  std::vector<glm::vec3> normals;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) normals.push_back(worldFromMap * mapNormal(i, j, w, h));
  std::vector<glm::dvec3> e(normals.size());
  if (method == kSh) {
    e = irradiance::shIrradiance(env, order, normals);
  } else if (method == kDownsampled) {
    e = reducedSource(env.map.levels[0], sourceHeight, worldFromMap).irradiance(normals);
  } else {
    e = irradiance::GroundTruth(env).irradiance(normals);
  }
  Image img(w, h);
  for (size_t k = 0; k < e.size(); ++k) img.pixels[k] = glm::vec3(e[k]);
  return img;
}

Precomputed precompute(const Environment& env, const ParamValues& p) {
  Precomputed pre;
  const Image map = irradianceMapImage(env, p.integer("height"), p.integer("method"), p.integer("sh_order"),
                                       p.integer("source_height"));
  pre.textures["u_irradianceMap"] = Texture2D::fromImage(map, Wrap::Repeat, Wrap::ClampToEdge, false);
  return pre;
}

glm::vec3 irradianceMap(const Texture2D& map, const glm::mat3& envFromWorld, glm::vec3 n) {
  return map.sampleLod(mapUv(envFromWorld * n, map.height()), 0.0f);
}

CpuShader cpuTwin(const ShadeInputs& in) {
  const Texture2D* map = &in.pre.texture("u_irradianceMap");
  const glm::mat3 envFromWorld = in.env.envFromWorld;
  return [=](const Surface& s) { return irradianceMap(*map, envFromWorld, s.normal); };
}

CpuShader reference(const ShadeInputs& in) { return irradiance::groundTruthShader(in.env, in.referenceQuality); }

// Its registry row (technique/registry.cpp lists it).
Technique row() {
  return {
      .name = "irradiance-map",
      .family = "irradiance",
      .question = kIrradianceQuestion,
      .summary = "Lat-long irradiance map of the environment, looked up by the normal",
      .formula = kFormula,
      .quantity = Quantity::Irradiance,
      .params = {P::integer("height", 32, 4, 256, "texels", "map height (width is twice it)").sweeping({8, 16, 64}),
                 P::integer("method", 2, 0, 2, "", "generation: 0 brute force over every texel (slow), 1 SH of order sh_order, 2 brute force over a source of source_height rows"),
                 P::integer("sh_order", 16, 2, 32, "bands", "method 1's SH order").sweepingWith({8, 12, 16}, "method", 1),
                 P::integer("source_height", 32, 2, 4096, "texels", "method 2: the source reduced to about this many rows, each block one point light at its flux centroid")
                     .sweepingWith({32, 64, 128}, "method", 2)},
      .precompute = precompute,
      .glsl = "irradiance/irradiance_map.glsl",
      .cpu = cpuTwin,
      .tolerance = kTexturedTolerance,
      .reference = reference};
}

}  // namespace shadelab::twin::irradiance_map
