#include "brdf/dfg.h"

#include <glm/gtc/packing.hpp>

#include "brdf/ggx_microfacet.h"
#include "core/error.h"

namespace shadelab::dfg {

const char* depthName(Depth d) { return d == Depth::Unorm8 ? "8-bit" : d == Depth::Half ? "half" : "float"; }

Depth parseDepth(const std::string& name) {
  for (Depth d : {Depth::Unorm8, Depth::Half, Depth::Float})
    if (name == depthName(d)) return d;
  throw Error("unknown DFG table depth '" + name + "' (8-bit, half or float)");
}

float quantize(float x, Depth d) {
  if (d == Depth::Unorm8) return std::round(std::clamp(x, 0.0f, 1.0f) * 255.0f) / 255.0f;
  if (d == Depth::Half) return glm::unpackHalf1x16(glm::packHalf1x16(x));
  return x;
}

int bytesPerTexel(Depth d) { return d == Depth::Unorm8 ? 2 : d == Depth::Half ? 4 : 8; }

Texture2D table(int size, Depth depth, int nodes) {
  if (size < 2 || size > 1024) throw Error("DFG table: size " + std::to_string(size) + " outside [2, 1024]");
  Image img(size, size);
#pragma omp parallel for collapse(2) schedule(dynamic, 4)
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double nv = double(i) / (size - 1), roughness = double(j) / (size - 1);
      const glm::dvec2 ab = ggx::splitSumDfg(nv, ggx::alphaFromRoughness(roughness), nodes);
      img.at(i, j) = glm::vec3(quantize(float(ab.x), depth), quantize(float(ab.y), depth), 0.0f);
    }
  Texture2D t;
  t.wrapS = t.wrapT = Wrap::ClampToEdge;
  t.levels.push_back(std::move(img));
  return t;
}

glm::vec2 tableUv(float nv, float roughness, int size) {
  const float cells = float(size);
  return {(std::clamp(nv, 0.0f, 1.0f) * (cells - 1.0f) + 0.5f) / cells, (std::clamp(roughness, 0.0f, 1.0f) * (cells - 1.0f) + 0.5f) / cells};
}

}  // namespace shadelab::dfg
