// References that are converged and say how well (issue 11): the mirror reference resolves a
// small sun inside a footprint (quality 1 against 4), map mirrors do not get worse with size
// against it, every mirror filter renders on both GL backends like its twin, and the GL
// sphere-light-exact matches its twin pixel by pixel at the terminator.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "core/diff.h"
#include "helpers.h"
#include "reflection/mirror_common.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/cpu_renderer.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

const Environment& envNamed(const std::string& name) {
  static std::map<std::string, Environment> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, loadEnvironment(test::mediaPath("world/" + name + ".exr"), 0.0f, 0.0f)).first;
  return it->second;
}

// The default config's view of the sphere (config/default.toml).
RenderJob sphereJob(const std::string& technique, const Environment& env, int w, int h) {
  RenderJob j;
  j.technique = &findTechnique(technique);
  j.params = ParamValues(j.technique->params);
  j.camera = Camera{{0.0f, 0.6f, 3.2f}, {0, 0, 0}, 45.0f};
  j.width = w;
  j.height = h;
  j.env = &env;
  return j;
}

// The pixels where the object is (the ray cast both paths do).
std::vector<bool> surfaceMask(const RenderJob& j) {
  const CameraFrame f = cameraFrame(j.camera, j.width, j.height);
  std::vector<bool> m(size_t(j.width) * j.height);
  for (int y = 0; y < j.height; ++y)
    for (int x = 0; x < j.width; ++x) {
      float t;
      m[size_t(y) * j.width + x] = intersectObject(j.object, f.origin, cameraRay(f, {x + 0.5f, y + 0.5f}), t);
    }
  return m;
}

// sqrt(sum |a - b|^2 / sum |b|^2) over the mask: relative RMSE over the surface.
double maskedRelRmse(const Image& a, const Image& b, const std::vector<bool>& mask) {
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      const glm::dvec3 d = glm::dvec3(a.pixels[i]) - glm::dvec3(b.pixels[i]);
      num += glm::dot(d, d);
      den += glm::dot(glm::dvec3(b.pixels[i]), glm::dvec3(b.pixels[i]));
    }
  return std::sqrt(num / std::max(den, 1e-300));
}

// RMS over the mask and channels of the difference in 8-bit sRGB codes after the default
// config's display transform (exposure -1 EV, ACES).
double maskedDisplayRms(const Image& a, const Image& b, const std::vector<bool>& mask) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) {
      const glm::dvec3 d = 255.0 * (glm::dvec3(displayTransform(a.pixels[i], -1.0f, ToneMap::Aces)) -
                                    glm::dvec3(displayTransform(b.pixels[i], -1.0f, ToneMap::Aces)));
      sum += glm::dot(d, d);
      n += 3;
    }
  return std::sqrt(sum / double(std::max<size_t>(n, 1)));
}

Image referenceAt(RenderJob j, int quality) {
  j.referenceQuality = quality;
  return renderCpu(j, {}, true);
}

const char* const kMapMirrors[] = {"cube-mirror", "isocube-mirror", "paraboloid-mirror", "octahedral-mirror",
                                   "octahedral-ea-mirror", "sinusoidal-mirror", "spheremap-mirror"};

}  // namespace

namespace {
// The mirror reference has converged where a small sun lies in a footprint: JOB is cube-mirror's
// frame on NAME's map, Q4 its reference at quality 4, OWN quality 1 against it; SMALLEST the
// least relative RMSE against Q4 of the map mirrors at size 512, trilinear and supersampled
// (BEST which), from the test below that renders them.
void checkSunConverged(const char* name, const RenderJob& job, const std::vector<bool>& mask, const Image& q4, double own,
                       double smallest, std::string best) {
  const Environment& env = *job.env;
  // A plainer reference: 8 x 8 rays per pixel at level 0, no footprint integral.
  const Technique plain{.name = "plain", .family = "reflection", .summary = "", .formula = "",
                        .quantity = Quantity::Radiance, .glsl = "", .cpu = nullptr, .tolerance = {},
                        .reference = [](const ShadeInputs& in) -> CpuShader {
                          const Environment* env = &in.env;
                          return [env](const Surface& s) {
                            glm::vec3 sum(0.0f);
                            for (int j = 0; j < 8; ++j)
                              for (int i = 0; i < 8; ++i)
                                sum += env->environmentRadiance(
                                    twin::footprintDirection(s, (i + 0.5f) / 8 - 0.5f, (j + 0.5f) / 8 - 0.5f), {}, {});
                            return sum / 64.0f;
                          };
                        }};
  RenderJob old = job;
  old.technique = &plain;
  const double oldError = maskedRelRmse(renderCpu(old, {}, true), q4, mask);
  // The smallest error charted against it: every mirror at its largest swept size, trilinear
  // and supersampled (SMALLEST), and the equirect mirror (the source itself) with each filter.
  for (int filter : {1, 2, 3}) {
    RenderJob tj = sphereJob("equirect-mirror", env, 192, 108);
    tj.params.set("filter", filter);
    const double err = maskedRelRmse(renderCpu(tj, {}), q4, mask);
    if (err < smallest) smallest = err, best = "equirect-mirror filter " + std::to_string(filter);
  }
  // An independent check of the split: plain rays, 256 x 256 per pixel, at the 16 brightest
  // surface pixels (where the sun is), against the reference at quality 4.
  const CameraFrame cf = cameraFrame(job.camera, job.width, job.height);
  std::vector<size_t> order;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) order.push_back(i);
  std::partial_sort(order.begin(), order.begin() + 16, order.end(),
                    [&](size_t a, size_t b) { return glm::length(q4.pixels[a]) > glm::length(q4.pixels[b]); });
  double worstBrute = 0.0;
  for (int k = 0; k < 16; ++k) {
    const glm::vec2 px(float(order[k] % job.width) + 0.5f, float(order[k] / job.width) + 0.5f);
    const glm::vec3 rd = cameraRay(cf, px);
    float tHit;
    REQUIRE(intersectObject(job.object, cf.origin, rd, tHit));
    const Surface s = surfaceAt(job.object, cf, px, rd, tHit);
    glm::dvec3 sum(0.0);
    constexpr int m = 256;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i)
        sum += glm::dvec3(env.environmentRadiance(twin::footprintDirection(s, (i + 0.5f) / m - 0.5f, (j + 0.5f) / m - 0.5f), {}, {}));
    const glm::dvec3 brute = sum / double(m * m), want(q4.pixels[order[k]]);
    worstBrute = std::max(worstBrute, glm::length(brute - want) / glm::length(brute));
  }
  MESSAGE(std::string(name) << ": at the 16 brightest pixels, 256 x 256 plain rays vs the reference: worst " << worstBrute);
  CHECK(worstBrute < 0.01);
  MESSAGE(std::string(name) << ": mirror reference quality 1 vs 4: " << own << " relative RMSE over the sphere; the old 8x8 rays vs it: "
               << oldError << "; smallest technique error: " << smallest << " (" << best << ")");
  CAPTURE(name);
  CHECK(own < 0.1 * smallest);
  CHECK(own < 0.1 * oldError);  // the old reference was not converged: the new one is well below it
}
}  // namespace

TEST_CASE("references: each family's reference at quality 1 against 4 (own error) - studio included") {
  // One technique per reference kind; the figures are printed for the report, and held small.
  struct Row { const char* technique; double limit; };
  // Limits: a few times what was measured at this frame (mirror 2.7e-3: a tiny frame's footprints
  // are large, 5e-4 at the bench's; lights 1.5e-8; brute-force irradiance 3.2e-5; the
  // ambient-reflectance lobe integral 0, below float: 1.5e-11 from 8 nodes a cut to 32,
  // tests/test_irradiance.cpp; glossy brute force 3.5e-4).
  const Row rows[] = {{"cube-mirror", 1e-2}, {"sphere-light-exact", 1e-6}, {"phong", 1e-6}, {"sh-irradiance", 5e-4},
                      {"ambient-reflectance", 1e-6}, {"glossy-cube", 1e-3}};
  for (const char* name : {"city", "sunrise", "studio"})
    for (const Row& r : rows) {
      const RenderJob job = sphereJob(r.technique, envNamed(name), 64, 36);
      const double own = maskedRelRmse(referenceAt(job, 1), referenceAt(job, 4), surfaceMask(job));
      MESSAGE(std::string(name) << " " << std::string(r.technique) << ": reference quality 1 vs 4 = " << own);
      CAPTURE(name);
      CAPTURE(r.technique);
      CHECK(own < r.limit);
    }
}

// One test for both (the references, and every map precompute up to 512, are most of the work):
// on city and sunrise the reference's convergence where the sun lies (checkSunConverged) reads
// the same frame, references and size-512 renders.
TEST_CASE("mirrors: against the converged reference no map gets worse as it grows (city - sunrise - studio) - the reference converged where a small sun lies") {
  // In display space (the default config's exposure -1 and ACES, 8-bit sRGB codes), the figure
  // the eye judges; the linear relative RMSE is printed beside it. On city and sunrise the linear
  // figure is decided by the few pixels where the sun lies in a long rim footprint, and an
  // isotropic lookup (trilinear, or each supersample's) smears or misses it by 50-100% at any
  // size: its small ups and downs there are the filter's, not the map's.
  const int sizes[] = {16, 32, 64, 128, 256, 512};
  for (const char* name : {"city", "sunrise", "studio"}) {
    const Environment& env = envNamed(name);
    const RenderJob base = sphereJob("cube-mirror", env, 192, 108);  // the bench's frame
    const std::vector<bool> mask = surfaceMask(base);
    const Image ref = referenceAt(base, 4);
    const Image ref1 = referenceAt(base, 1);
    const double own = maskedRelRmse(ref1, ref, mask), ownDisplay = maskedDisplayRms(ref1, ref, mask);
    double smallest = 1e30;  // the least relative RMSE at size 512 (checkSunConverged)
    std::string best;
    for (const char* t : kMapMirrors) {
      std::ostringstream line[2];
      double previous[2] = {1e30, 1e30};
      for (int n : sizes) {
        RenderJob j = sphereJob(t, env, 192, 108);
        j.params.set("size", n);
        const Precomputed pre = precomputeFor(j);
        for (int k = 0; k < 2; ++k) {
          j.params.set("filter", k == 0 ? 1 : 3);  // trilinear, supersample
          const Image img = renderCpu(j, pre);
          const double err = maskedDisplayRms(img, ref, mask), rel = maskedRelRmse(img, ref, mask);
          line[k] << " " << n << ": " << err << " (" << rel << ")";
          if (n == 512 && rel < smallest) smallest = rel, best = std::string(t) + " filter " + std::to_string(k == 0 ? 1 : 3);
          CAPTURE(name);
          CAPTURE(t);
          CAPTURE(n);
          CAPTURE(k);
          CAPTURE(ownDisplay);
          // Beyond the reference's own error and 0.05 code values (float noise of the plateau).
          CHECK(err <= previous[k] + ownDisplay + 0.05);
          previous[k] = err;
        }
      }
      MESSAGE(std::string(name) << " " << std::string(t) << ", display RMS in 8-bit codes (linear rel RMSE); reference's own "
                                << ownDisplay << " (" << own << "): trilinear" << line[0].str() << " | supersample" << line[1].str());
    }
    if (std::string(name) != "studio") checkSunConverged(name, base, mask, ref, own, smallest, best);
  }
}

TEST_CASE("mirrors: every filter renders on osmesa and egl like its twin - and moves the floor") {
  const Environment& env = envNamed("city");
  const char* const mirrors[] = {"equirect-mirror", "cube-mirror", "isocube-mirror", "paraboloid-mirror",
                                 "octahedral-mirror", "octahedral-ea-mirror", "sinusoidal-mirror", "spheremap-mirror"};
  const RenderJob base = sphereJob("cube-mirror", env, 160, 90);
  const std::vector<bool> mask = surfaceMask(base);
  const Image ref = referenceAt(base, 1);
  // Both backends' contexts at once: each filter's precompute and twin are made once for both.
  std::vector<std::unique_ptr<GlRenderer>> gls;
  for (const char* backend : {"osmesa", "egl"}) gls.push_back(std::make_unique<GlRenderer>(backend));
  for (const char* t : mirrors) {
    std::ostringstream line;
    PrecomputeCache precomputes;  // the filters that the precompute does not read share it
    for (int filter = 0; filter < 4; ++filter) {
      RenderJob j = sphereJob(t, env, 160, 90);
      j.params.set("filter", filter);
      const Precomputed& pre = precomputes.get(j).pre;
      const Image cpu = renderCpu(j, pre);
      const Tolerance& tol = j.technique->tolerance;
      for (const auto& gl : gls) {
        const DiffStats d = diffImages(gl->render(j, pre), cpu);
        CAPTURE(gl->description());
        CAPTURE(t);
        CAPTURE(filter);
        CAPTURE(d.relRmse);
        CAPTURE(d.outlierFraction);
        CHECK(d.nonFinite == 0);
        CHECK(d.relRmse <= tol.relRmse);
        CHECK(d.outlierFraction <= tol.outlierFraction);
      }
      line << " " << j.technique->param("filter")->choices[filter] << ": " << maskedDisplayRms(cpu, ref, mask) << " ("
           << maskedRelRmse(cpu, ref, mask) << ")";
    }
    MESSAGE("city " << std::string(t) << " at its default size, error vs the reference by filter, display RMS in 8-bit codes (linear rel RMSE):" << line.str());
  }
}

namespace {
// Surface pixels where a is off b by more than 1e-3 relative and kFloor of b's peak (RGB norm),
// and those more than 2% off (and kFloor of the peak). kFloor = 1e-7: just over float's
// resolution at the peak (6e-8); the undershoot is up to 7e-6 of the peak, so a floor of 1e-5
// would hide it.
constexpr double kFloor = 1e-7;
struct Tail {
  int pixels = 0, over1e3 = 0, over2pc = 0, raw1e3 = 0, raw2pc = 0;  // raw: no floor
  double worstOverPeak = 0.0, worstValueOverPeak = 0.0;  // the largest |a - b| / peak among pixels 1e-3 off, and its b / peak
};
Tail terminatorTail(const Image& a, const Image& b, const std::vector<bool>& mask) {
  double peak = 0.0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) peak = std::max(peak, double(glm::length(b.pixels[i])));
  Tail t;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    ++t.pixels;
    const double d = glm::length(glm::dvec3(a.pixels[i]) - glm::dvec3(b.pixels[i])), v = glm::length(b.pixels[i]);
    if (d > kFloor * peak && d > 1e-3 * v) ++t.over1e3;
    if (d > kFloor * peak && d > 0.02 * v) ++t.over2pc;
    t.raw1e3 += d > 1e-3 * v;
    if (d > 1e-3 * v && d / peak > t.worstOverPeak) t.worstOverPeak = d / peak, t.worstValueOverPeak = v / peak;
    t.raw2pc += d > 0.02 * v;
  }
  return t;
}
}  // namespace

TEST_CASE("sphere-light-exact: GL matches its twin pixel by pixel near the terminator - Mesa's acos and atan do not") {
  // The default rig on the sphere: its fill light sits low, so the sphere has a long terminator.
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
  RenderJob job = sphereJob("sphere-light-exact", env, 160, 90);
  const std::vector<bool> mask = surfaceMask(job);
  const Image cpu = renderCpu(job, {});
  const std::string lights = "scene/lights/sphere.glsl";
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    const Tail fixed = terminatorTail(gl.render(job, {}), cpu, mask);
    // The form before the fix: GLSL's acos and atan (Mesa's polynomials).
    std::string text = gl.loader().readFile(lights);
    for (auto [from, to] : {std::pair<std::string, std::string>{"atan2Accurate(q, y)", "acos(y)"},
                            {"atanAccurate(s / x)", "atan(s / x)"}}) {
      const size_t at = text.find(from);
      REQUIRE(at != std::string::npos);
      text.replace(at, from.size(), to);
    }
    gl.loader().setOverride(lights, text);
    gl.clearPrograms();
    const Tail before = terminatorTail(gl.render(job, {}), cpu, mask);
    gl.loader().clearOverrides();
    gl.clearPrograms();
    MESSAGE(std::string(backend) << ": of " << fixed.pixels << " surface pixels, over 1e-3 (and 1e-7 of the peak): before " << before.over1e3
                    << ", after " << fixed.over1e3 << "; over 2%: before " << before.over2pc << ", after " << fixed.over2pc << " (without the floor: over 1e-3 " << before.raw1e3 << " -> "
                    << fixed.raw1e3 << ", over 2% " << before.raw2pc << " -> " << fixed.raw2pc << "); worst |diff| / peak of those: before "
                    << before.worstOverPeak << " (at E/peak " << before.worstValueOverPeak << "), after " << fixed.worstOverPeak
                    << " (at E/peak " << fixed.worstValueOverPeak << ")");
    CAPTURE(backend);
    CHECK(fixed.over1e3 == 0);
    CHECK(before.over1e3 > 0);  // the check sees the undershoot the fix removes
  }
}
