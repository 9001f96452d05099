#include "reflection/mirror_common.h"

#include <cmath>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "mapping/maps.h"

namespace shadelab::twin {

Reflection mirrorReflection(const Surface& s, bool filtered) {
  const glm::vec3 r = glm::reflect(-s.view, s.normal);
  if (!filtered) return {r, 0.0f};
  const glm::vec3 rx = glm::reflect(-(s.view + s.dVdx), glm::normalize(s.normal + s.dNdx));
  const glm::vec3 ry = glm::reflect(-(s.view + s.dVdy), glm::normalize(s.normal + s.dNdy));
  return {r, glm::length(glm::cross(rx - r, ry - r))};
}

float footprintLod(float footprint, float texelSolidAngle, float maxLevel) {
  return glm::clamp(0.5f * std::log2(std::max(footprint, 1e-20f) / texelSolidAngle), 0.0f, maxLevel);
}

Precomputed precomputeMap(const Environment& env, const std::string& mapName, int n, const std::string& uniform,
                          const glm::mat3& frame) {
  const maps::MapSpec& eq = maps::findMap("equirect");
  const maps::MapSpec& to = maps::findMap(mapName);
  // Rotation is applied at lookup time by the frame; the map holds the unrotated environment.
  const maps::MapImage src = maps::makeMapImage(eq, env.map.levels[0], env.path);
  Image img = maps::resample(src, to, to.aspectW * n, to.aspectH * n, frame);
  Precomputed p;
  if (mapName == "cube" || mapName == "isocube") {
    p.cubes[uniform] = cube::CubeTexture::fromFaceList(img, true);
    p.floats["u_mapMaxLevel"] = float(p.cubes[uniform].maxLevel());
  } else {
    p.textures[uniform] = Texture2D::fromImage(std::move(img), to.wrapS, to.wrapT, true);
    p.floats["u_mapMaxLevel"] = float(p.textures[uniform].maxLevel());
  }
  return p;
}

CpuShader mirrorReference(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const Environment* env = &in.env;
  return [=](const Surface& s) {
    constexpr int k = 8;
    glm::vec3 sum(0.0f);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) {
        const float a = (i + 0.5f) / k - 0.5f, b = (j + 0.5f) / k - 0.5f;
        const glm::vec3 v = glm::normalize(s.view + a * s.dVdx + b * s.dVdy);
        const glm::vec3 n = glm::normalize(s.normal + a * s.dNdx + b * s.dNdy);
        sum += env->environmentRadiance(glm::reflect(-v, n), glm::vec3(0.0f), glm::vec3(0.0f));
      }
    return f0 * sum / float(k * k);
  };
}

glm::vec3 atlasMirror(const Texture2D& map, const AtlasMap& m, const glm::mat3& toMap, const Surface& s, bool filtered,
                      int n) {
  const Reflection rf = mirrorReflection(s, filtered);
  const glm::vec3 d = toMap * rf.r;
  const float lod = footprintLod(rf.footprint, m.texelSolidAngleAt(d, float(n)), float(map.maxLevel()));
  return map.sampleLod(m.dirToUv(d), lod);
}

CpuShader atlasMirrorTwin(const ShadeInputs& in, AtlasMirrorFn mirror) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const bool filtered = in.params.flag("filtered");
  const int n = in.params.integer("size");
  const Texture2D* map = &in.pre.textures.at("u_map");
  glm::mat3 toMap = in.env.envFromWorld;
  if (auto fx = in.pre.vec3s.find("u_mapFrameX"); fx != in.pre.vec3s.end())
    toMap = glm::transpose(glm::mat3(fx->second, in.pre.vec3s.at("u_mapFrameY"), in.pre.vec3s.at("u_mapFrameZ"))) * toMap;
  return [=](const Surface& s) { return f0 * mirror(*map, toMap, s, filtered, n); };
}

glm::mat3 viewFrame(glm::vec3 view) {
  const glm::vec3 z = -glm::normalize(view);
  glm::vec3 x = glm::cross(conv::kUp, z);
  if (glm::dot(x, x) < 1e-10f) x = glm::cross(conv::kBack, z);
  x = glm::normalize(x);
  return glm::mat3(x, glm::cross(z, x), z);
}

}  // namespace shadelab::twin
