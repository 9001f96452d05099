#include "reflection/mirror_common.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "core/conventions.h"
#include "core/error.h"
#include "mapping/equirect.h"
#include "mapping/maps.h"
#include "technique/rows.h"

namespace shadelab::twin {

MirrorFiltering mirrorFiltering(const ParamValues& p) {
  const std::string& f = p.choice("filter");
  const MirrorFilter filter = f == "none"          ? MirrorFilter::None
                              : f == "trilinear"   ? MirrorFilter::Trilinear
                              : f == "anisotropic" ? MirrorFilter::Anisotropic
                                                   : MirrorFilter::Supersample;
  SHADELAB_ASSERT(filter != MirrorFilter::Supersample || f == "supersample", "mirror filter '" + f + "' unknown");
  return {filter, p.integer("taps")};
}

float footprintLod(float footprint, float texelSolidAngle, float maxLevel) {
  return glm::clamp(0.5f * std::log2(std::max(footprint, 1e-20f) / texelSolidAngle), 0.0f, maxLevel);
}

Precomputed precomputeMap(const Environment& env, const std::string& mapName, int n, const std::string& uniform,
                          const glm::mat3& frame) {
  const mapping::MapSpec& eq = mapping::findMap("equirect");
  const mapping::MapSpec& to = mapping::findMap(mapName);
  // Rotation is applied at lookup time by the frame; the map holds the unrotated environment.
  const mapping::MapImage src = mapping::viewMapImage(eq, env.map, env.path);
  Image img = mapping::resample(src, to, to.aspectW * n, to.aspectH * n, frame);
  Precomputed p;
  if (mapName == "cube" || mapName == "isocube") {
    p.cubes[uniform] = CubeTexture::fromFaceList(img, true);
    p.floats["u_mapMaxLevel"] = float(p.cubes[uniform].maxLevel());
  } else {
    p.textures[uniform] = Texture2D::fromImage(std::move(img), to.wrapS, to.wrapT, true);
    p.floats["u_mapMaxLevel"] = float(p.textures[uniform].maxLevel());
  }
  return p;
}

glm::vec3 footprintDirection(const Surface& s, float a, float b) {
  const glm::vec3 v = glm::normalize(s.view + a * s.dVdx + b * s.dVdy);
  const glm::vec3 n = glm::normalize(s.normal + a * s.dNdx + b * s.dNdy);
  return glm::reflect(-v, n);
}

namespace {

// The source split texel by texel into rest + bright (bilinear filtering is linear, so the two
// fields add up to the source's exactly). rest has its luminance clamped at a threshold, so few
// stratified rays resolve it; bright holds what lies above (the sun), with each bright texel's
// bilinear support as a cone (centre direction, chord radius) for finding where it can land.
struct SplitSource {
  Texture2D rest, bright;
  std::vector<glm::vec3> dirs;  // map-frame centre directions of the bright texels
  std::vector<float> chords;    // chord radius of each one's bilinear support (|x - dir| <= chord)
};

float luminance(glm::vec3 c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }
float chordOf(float angle) { return 2.0f * std::sin(0.5f * std::min(angle, conv::kPi)); }

// At most maxBright texels, each over 16 x the mean luminance, go to the bright part.
SplitSource splitSource(const Texture2D& map, size_t maxBright) {
  const Image& src = map.levels[0];
  const int w = src.width, h = src.height;
  std::vector<float> y(src.pixels.size());
  double mean = 0.0;
  for (size_t i = 0; i < y.size(); ++i) mean += y[i] = luminance(src.pixels[i]);
  mean /= double(std::max<size_t>(y.size(), 1));
  float threshold = float(16.0 * mean);
  if (y.size() > maxBright) {
    std::vector<float> sorted = y;
    std::nth_element(sorted.begin(), sorted.begin() + maxBright, sorted.end(), std::greater<float>());
    threshold = std::max(threshold, sorted[maxBright]);
  }
  Image rest = src, bright(w, h);
  SplitSource s;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const size_t k = size_t(j) * w + i;
      if (!(y[k] > threshold)) continue;
      const glm::vec3 kept = src.pixels[k] * (threshold / y[k]);
      rest.pixels[k] = kept;
      bright.pixels[k] = src.pixels[k] - kept;
      // The texel's bilinear weight is non-zero within one texel of its centre (GL rules).
      const glm::vec2 c((i + 0.5f) / w, (j + 0.5f) / h);
      const glm::vec3 d = mapping::equirectUvToDir(c);
      float reach = 0.0f;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const glm::vec2 q(c.x + di / float(w), std::clamp(c.y + dj / float(h), 0.0f, 1.0f));
          reach = std::max(reach, std::acos(std::clamp(glm::dot(d, mapping::equirectUvToDir(q)), -1.0f, 1.0f)));
        }
      s.dirs.push_back(d);
      s.chords.push_back(chordOf(1.1f * reach + 1e-5f));
    }
  s.rest = Texture2D::fromImage(std::move(rest), map.wrapS, map.wrapT, false);
  s.bright = Texture2D::fromImage(std::move(bright), map.wrapS, map.wrapT, false);
  return s;
}

// Chord radius of the cone around `centre` holding the footprint directions at the given
// (a, b) corners (map frame), with a margin for the curvature between them.
template <size_t N>
float coneChord(glm::vec3 centre, const std::array<glm::vec3, N>& pts) {
  float m = 0.0f;
  for (const glm::vec3& p : pts) m = std::max(m, glm::length(p - centre));
  return 1.5f * m + 1e-5f;
}

}  // namespace

CpuShader mirrorReference(const ShadeInputs& in) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const int f = referenceUpsampling(in.referenceQuality);
  const int k = 16 * f;  // rest: k x k stratified rays (8 x 8 left 1.3 sRGB codes of own error on city)
  const int cells = 16;  // bright: cells x cells cells over the pixel ...
  const int sub = 8 * f; // ... each one that can see a bright texel sampled sub x sub times
  const auto split = std::make_shared<const SplitSource>(splitSource(in.env.map, 1024));
  const glm::mat3 toMap = in.env.envFromWorld;
  return [=](const Surface& s) {
    const SplitSource& sp = *split;
    const auto dirAt = [&](float a, float b) { return glm::normalize(toMap * footprintDirection(s, a, b)); };
    glm::vec3 rest(0.0f);
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i)
        rest += sp.rest.bilinear(0, mapping::equirectDirToUv(dirAt((i + 0.5f) / k - 0.5f, (j + 0.5f) / k - 0.5f)));
    rest /= float(k * k);
    if (sp.dirs.empty()) return f0 * rest;
    // The bright texels whose support can meet the footprint (a cone through 5 x 5 of its points).
    const glm::vec3 c = dirAt(0.0f, 0.0f);
    std::array<glm::vec3, 25> edge;
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) edge[j * 5 + i] = dirAt(i * 0.25f - 0.5f, j * 0.25f - 0.5f);
    const float pixelChord = 1.5f * coneChord(c, edge);
    std::vector<size_t> near;
    for (size_t t = 0; t < sp.dirs.size(); ++t)
      if (glm::length(sp.dirs[t] - c) <= pixelChord + sp.chords[t]) near.push_back(t);
    if (near.empty()) return f0 * rest;
    // The bright field sampled densely, only in the cells whose cone meets one of those supports.
    glm::vec3 bright(0.0f);
    const float cw = 1.0f / cells;
    for (int cj = 0; cj < cells; ++cj)
      for (int ci = 0; ci < cells; ++ci) {
        const float a0 = ci * cw - 0.5f, b0 = cj * cw - 0.5f;
        const glm::vec3 cc = dirAt(a0 + 0.5f * cw, b0 + 0.5f * cw);
        const float chord = coneChord(cc, std::array<glm::vec3, 4>{dirAt(a0, b0), dirAt(a0 + cw, b0), dirAt(a0, b0 + cw),
                                                                   dirAt(a0 + cw, b0 + cw)});
        bool hit = false;
        for (size_t t : near) hit = hit || glm::length(sp.dirs[t] - cc) <= chord + sp.chords[t];
        if (!hit) continue;
        for (int j = 0; j < sub; ++j)
          for (int i = 0; i < sub; ++i)
            bright += sp.bright.bilinear(0, mapping::equirectDirToUv(dirAt(a0 + (i + 0.5f) * cw / sub, b0 + (j + 0.5f) * cw / sub)));
      }
    return f0 * (rest + bright / float(cells * cells * sub * sub));
  };
}

glm::vec3 mapMirror(const Texture2D& map, glm::vec2 where, float texelSolidAngle, glm::vec3 dx, glm::vec3 dy) {
  return map.sampleLod(where, footprintLod(glm::length(glm::cross(dx, dy)), texelSolidAngle, float(map.maxLevel())));
}
glm::vec3 mapMirror(const CubeTexture& map, glm::vec3 where, float texelSolidAngle, glm::vec3 dx, glm::vec3 dy) {
  return map.sampleLod(where, footprintLod(glm::length(glm::cross(dx, dy)), texelSolidAngle, float(map.maxLevel())));
}

namespace {
const Texture2D& mirrorMap(const Precomputed& pre, const Texture2D*) { return pre.texture("u_map"); }
const CubeTexture& mirrorMap(const Precomputed& pre, const CubeTexture*) { return pre.cube("u_map"); }

template <class Map>
CpuShader anyMapMirrorTwin(const ShadeInputs& in, MapMirrorFn<Map> mirror) {
  const glm::vec3 f0 = in.params.vec("reflectance");
  const MirrorFiltering filter = mirrorFiltering(in.params);
  const int n = in.params.integer("size");
  const Map* map = &mirrorMap(in.pre, static_cast<const Map*>(nullptr));
  glm::mat3 toMap = in.env.envFromWorld;
  if (auto fx = in.pre.vec3s.find("u_mapFrameX"); fx != in.pre.vec3s.end())
    toMap = glm::transpose(glm::mat3(fx->second, in.pre.vec3("u_mapFrameY"), in.pre.vec3("u_mapFrameZ"))) * toMap;
  return [=](const Surface& s) {
    return f0 * filteredMirror(s, filter, [&](glm::vec3 r, glm::vec3 dx, glm::vec3 dy) { return mirror(*map, toMap, r, dx, dy, n); });
  };
}
}  // namespace

CpuShader mapMirrorTwin(const ShadeInputs& in, MapMirrorFn<Texture2D> mirror) { return anyMapMirrorTwin(in, mirror); }
CpuShader mapMirrorTwin(const ShadeInputs& in, MapMirrorFn<CubeTexture> mirror) { return anyMapMirrorTwin(in, mirror); }

glm::mat3 viewFrame(glm::vec3 view) {
  const glm::vec3 z = -glm::normalize(view);
  glm::vec3 x = glm::cross(conv::kUp, z);
  if (glm::dot(x, x) < 1e-10f) x = glm::cross(conv::kBack, z);
  x = glm::normalize(x);
  return glm::mat3(x, glm::cross(z, x), z);
}

Technique mapMirrorRow(const MapMirrorRow& m) {
  return {
      .name = m.name,
      .family = "reflection",
      .question = kMirrorQuestion,
      .summary = m.summary,
      .formula = m.formula,
      .quantity = Quantity::Radiance,
      .params = mirrorParams(m.size, m.extra),
      .precompute = m.precompute,
      .glsl = m.glsl,
      .cpu = m.cpu,
      .tolerance = kTexturedTolerance,
      .reference = mirrorReference,
      .branchTolerances = {kAnisotropicMirrorTolerance}};
}

}  // namespace shadelab::twin
