// Irradiance benchmark and error figures: every irradiance technique against the brute-force
// ground truth on city, sunrise and studio; SH orders 1..8 with each window; SH9 projection time
// against streaming the same texels once; brute-force vs fast irradiance-map generation.
// Run: build/shadelab-irradiance-bench [--normals N] [--json FILE]. Medians; ratios from one run.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include "core/diff.h"
#include "core/error.h"
#include "irradiance/ground_truth.h"
#include "sh/sh.h"
#include "technique/registry.h"

using namespace shadelab;
using Clock = std::chrono::steady_clock;
using json = nlohmann::ordered_json;

namespace {

// Writes a buffer larger than the caches, so that the next run reads its map from memory.
void evictCaches() {
  static std::vector<char> junk(size_t(256) << 20);
  for (size_t i = 0; i < junk.size(); i += 64) junk[i] = char(junk[i] + 1);
}

double medianMs(int runs, const std::function<void()>& f, bool cold = false) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    if (cold) evictCaches();
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

// The figures of core/diff.h over the normals, and the lowest E component (ringing below 0).
struct ErrorStats {
  DiffStats d;
  double minE;
};

ErrorStats errorOf(const std::vector<glm::vec3>& got, const std::vector<glm::dvec3>& truth) {
  double lo = 1e300;
  for (const glm::vec3& g : got) lo = std::min({lo, double(g.x), double(g.y), double(g.z)});
  return {diffValues(got, truth), lo};
}

std::vector<glm::vec3> evalAll(const Technique& t, const Environment& env, const ParamValues& p,
                               const std::vector<glm::vec3>& normals) {
  const Precomputed pre = t.prepare(env, p);
  const CpuShader shade = t.cpu(ShadeInputs{p, pre, env});
  std::vector<glm::vec3> out;
  for (glm::vec3 n : normals) {
    Surface s{};
    s.normal = n, s.view = n;
    out.push_back(shade(s));
  }
  return out;
}

// Reads every texel once, with the projection's own row kernel minus the trigonometry.
glm::dvec3 streamOnce(const Image& img) {
  glm::dvec3 total(0.0);
#pragma omp parallel
  {
    glm::dvec3 local(0.0);
#pragma omp for schedule(static)
    for (int j = 0; j < img.height; ++j) {
      const float* row = &img.pixels[size_t(j) * img.width].x;
      const int n = 3 * img.width;
      float acc[24] = {};
      for (int q = 0; q + 24 <= n; q += 24)
        for (int s = 0; s < 24; ++s) acc[s] += row[q + s];
      for (int lane = 0; lane < 24; ++lane) local[lane % 3] += acc[lane];
    }
#pragma omp critical
    total += local;
  }
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadelab irradiance benchmark: errors against brute force, projection and generation times"};
  int normalsN = 2000, runs = 15, mapHeight = 55;
  int threads = 1;
  std::string jsonOut;
  app.add_option("--threads", threads, "OpenMP threads for the timings (1: steadiest on a shared machine)")->capture_default_str();
  app.add_option("--normals", normalsN, "normals (Fibonacci sphere) for the error figures")->capture_default_str();
  app.add_option("--runs", runs, "timed runs per fast measurement (median)")->capture_default_str();
  app.add_option("--map-height", mapHeight, "irradiance-map height for the generation timing (55: 110x55 ~ 6x32^2 texels)")->capture_default_str();
  app.add_option("--json", jsonOut, "also write the figures to this JSON file");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<glm::vec3> normals = irradiance::sphereDirections(normalsN);
    json out = {{"threads", omp_get_max_threads()}, {"normals", normalsN}};
    json errors = json::array();
    std::printf("errors over %d normals against brute force (core/diff.h figures; min E)\n", normalsN);
    for (const char* name : {"city", "sunrise", "studio"}) {
      const Environment env = loadEnvironment(std::string(SHADELAB_SOURCE_DIR) + "/media/world/" + name + ".exr", 0, 0);
      const std::vector<glm::dvec3> truth = irradiance::GroundTruth(env).irradiance(normals);
      auto report = [&](const std::string& label, const std::vector<glm::vec3>& got) {
        const ErrorStats e = errorOf(got, truth);
        std::printf("  %-8s %-34s rel RMSE %8.4f%%  p99 rel %8.4f%%  max rel %8.4f%%  max/peak %8.4f%%  min E %9.4f\n", name,
                    label.c_str(), 100 * e.d.relRmse, 100 * e.d.p99Rel, 100 * e.d.maxRel, 100 * e.d.maxAbsOverPeak, e.minE);
        errors.push_back({{"env", name}, {"technique", label}, {"rel_rmse", e.d.relRmse}, {"p99_rel", e.d.p99Rel},
                          {"max_rel", e.d.maxRel}, {"max_abs_over_peak", e.d.maxAbsOverPeak}, {"min_e", e.minE}});
      };
      for (const Technique& t : techniques()) {
        if (t.quantity != Quantity::Irradiance) continue;
        if (t.name == "irradiance-map") {
          for (int order : {8, 12, 16}) {
            ParamValues p(t.params);
            p.set("method", 1), p.set("sh_order", order);
            report("irradiance-map h32 SH-" + std::to_string(order), evalAll(t, env, p, normals));
          }
          for (int sh : {32, 64, 128}) {
            ParamValues p(t.params);
            p.set("method", 2), p.set("source_height", sh);
            report("irradiance-map h32 source " + std::to_string(2 * sh) + "x" + std::to_string(sh), evalAll(t, env, p, normals));
          }
          continue;
        }
        if (t.name != "sh-irradiance") {
          report(t.name, evalAll(t, env, ParamValues(t.params), normals));
          continue;
        }
        for (int order = 1; order <= 8; ++order)
          for (int w = 0; w <= 2; ++w) {
            ParamValues p(t.params);
            p.set("order", order), p.set("window", w);
            report("sh-irradiance order " + std::to_string(order) + " " + sh::windowName(sh::Window(w)), evalAll(t, env, p, normals));
          }
      }
    }
    out["errors"] = errors;

    // Timings on city (1024x512).
    omp_set_num_threads(threads);
    const Environment city = loadEnvironment(std::string(SHADELAB_SOURCE_DIR) + "/media/world/city.exr", 0, 0);
    const Image& img = city.map.levels[0];
    volatile double sink = 0;
    const double streamMs = medianMs(runs, [&] { sink = sink + streamOnce(img).x; });
    const double sh9Ms = medianMs(runs, [&] { sink = sink + sh::project(img, 3)[0].x; });
    const double streamColdMs = medianMs(runs, [&] { sink = sink + streamOnce(img).x; }, true);
    const double sh9ColdMs = medianMs(runs, [&] { sink = sink + sh::project(img, 3)[0].x; }, true);
    const double sh16Ms = medianMs(std::max(3, runs / 3), [&] { sink = sink + sh::project(img, 16)[0].x; });
    const double refMs = medianMs(1, [&] { sink = sink + sh::projectReference(img, 3)[0].x; });
    std::printf("\n%dx%d map, %d OpenMP threads (machine shared with other agents)\n", img.width, img.height, omp_get_max_threads());
    std::printf("  map in cache:   stream texels once %8.3f ms, SH9 projection %8.3f ms (%.2fx)\n", streamMs, sh9Ms, sh9Ms / streamMs);
    std::printf("  map from memory: stream texels once %8.3f ms, SH9 projection %8.3f ms (%.2fx; goal <= 2x)\n",
                streamColdMs, sh9ColdMs, sh9ColdMs / streamColdMs);
    std::printf("  SH order-16 projection %8.2f ms; SH9 per-texel reference projection %8.2f ms\n", sh16Ms, refMs);
    out["timing"] = {{"width", img.width}, {"height", img.height}, {"stream_ms", streamMs}, {"sh9_projection_ms", sh9Ms},
                     {"sh9_over_stream", sh9Ms / streamMs},
                     {"stream_cold_ms", streamColdMs}, {"sh9_projection_cold_ms", sh9ColdMs}, {"sh9_over_stream_cold", sh9ColdMs / streamColdMs}, {"sh16_projection_ms", sh16Ms}, {"sh9_reference_projection_ms", refMs}};

    const Technique& map = findTechnique("irradiance-map");
    json maps = json::array();
    for (const char* name : {"city", "sunrise", "studio"}) {
      const Environment env = loadEnvironment(std::string(SHADELAB_SOURCE_DIR) + "/media/world/" + name + ".exr", 0, 0);
      ParamValues slow(map.params);
      slow.set("height", mapHeight), slow.set("method", 0);
      Precomputed ps;
      const double slowMs = medianMs(1, [&] { ps = map.precompute(env, slow); });
      const Image& b = ps.textures.at("u_irradianceMap").levels[0];
      std::printf("  %-8s irradiance map %dx%d: brute force %8.1f ms\n", name, b.width, b.height, slowMs);
      struct Variant {
        std::string label;
        int method, value;
      };
      for (const Variant& v : {Variant{"SH-8", 1, 8}, Variant{"SH-12", 1, 12}, Variant{"SH-16", 1, 16},
                               Variant{"source 64x32", 2, 32}, Variant{"source 128x64", 2, 64}, Variant{"source 256x128", 2, 128}}) {
        ParamValues fast(map.params);
        fast.set("height", mapHeight), fast.set("method", v.method);
        fast.set(v.method == 1 ? "sh_order" : "source_height", v.value);
        Precomputed pf;
        const double fastMs = medianMs(std::max(3, runs / 3), [&] { pf = map.precompute(env, fast); });
        const Image& a = pf.textures.at("u_irradianceMap").levels[0];
        const DiffStats d = diffImages(a, b);  // every texel of the map
        const double rel = d.relRmse, maxRel = d.maxRel;
        std::printf("           %-15s %7.2f ms (1/%.0f of brute force), rel RMSE %.4f%%, max rel %.4f%% (goal: <= 1/100 at <= 0.5%%)\n",
                    v.label.c_str(), fastMs, slowMs / fastMs, 100 * rel, 100 * maxRel);
        maps.push_back({{"env", name}, {"width", a.width}, {"height", a.height}, {"fast_path", v.label}, {"brute_force_ms", slowMs},
                        {"fast_ms", fastMs}, {"speedup", slowMs / fastMs}, {"fast_rel_rmse", rel}, {"fast_max_rel", maxRel}});
      }
    }
    out["irradiance_map"] = maps;
    if (!jsonOut.empty()) std::ofstream(jsonOut) << out.dump(2) << "\n";
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
