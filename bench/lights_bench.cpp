// Speed and accuracy of the lighting techniques under the default light rig: each technique
// with an exact reference, its error against that reference over the object's pixels (relative
// RMSE, max, p99 relative) and its frame time on a GL backend and on the CPU twin.
// Run: build/shadelab-lights-bench [--width W --height H --backend osmesa --json out.json]
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/diff.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "technique/registry.h"
#include "core/conventions.h"

using namespace shadelab;
using Clock = std::chrono::steady_clock;

namespace {

double medianMs(int runs, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

// Over the pixels that see the object only (the background is not the technique's): the
// figures of core/diff.h.
DiffStats errorOnObject(const Image& a, const Image& ref, const RenderJob& job) {
  const PixelMask mask = surfaceMask(job);
  return diffImages(a, ref, DiffOptions{&mask, DisplaySpec{}});
}

// Parameter settings measured besides the defaults: the registry's sweep of each parameter
// (ParamSpec::sweep), the same lists `shadelab bench` uses, against the default's reference; a
// material sweep (sweepChangesReference) changes the reference itself and is left to `bench`;
// the other families, here under no environment light, are left to `bench` too.
std::vector<std::pair<std::string, ParamValue>> variants(const Technique& t) {
  std::vector<std::pair<std::string, ParamValue>> out;
  if (t.family != "lighting") return out;
  for (const ParamSpec& p : t.params)
    if (!p.sweepChangesReference)
      for (const ParamValue& v : p.sweep) out.emplace_back(p.name, v);
  return out;
}

// The seed's sphere formula against the exact one as the sphere sinks below the horizon:
// E_seed / E_exact - 1 at angles theta of its centre from the normal.
void printSeedSweep(nlohmann::ordered_json& results) {
  const double pi = conv::kPiD;
  std::printf("\nsphere-light-seed / exact - 1 (theta: angle of the centre from the normal; sigma: angular radius)\n");
  std::printf("%-10s", "sigma");
  const double thetas[] = {0, 45, 70, 80, 85, 90, 95, 100, 110};
  for (double t : thetas) std::printf(" %8.0f", t);
  std::printf("\n");
  for (double sigmaDeg : {5.0, 15.0, 30.0, 45.0}) {
    std::printf("%-10.0f", sigmaDeg);
    const double s2 = std::pow(std::sin(sigmaDeg * pi / 180), 2);
    for (double t : thetas) {
      const double c = std::cos(t * pi / 180), exact = sphereIrradianceExact(s2, c), seed = pi * s2 * std::max(c, 0.0);
      const double rel = exact > 0 ? seed / exact - 1.0 : (seed > 0 ? INFINITY : 0.0);
      if (exact > 0) std::printf(" %8.3f", rel);
      else std::printf(" %8s", "(0)");
      results.push_back({{"sweep", "sphere-light-seed vs exact"}, {"sigma_deg", sigmaDeg}, {"theta_deg", t},
                         {"seed_over_exact_minus_1", exact > 0 ? rel : 0.0}, {"exact_over_L", exact}});
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadelab lighting techniques: error against the exact reference, and frame time"};
  int width = 320, height = 180, frames = 9, cpuFrames = 3;
  std::string backend = "osmesa", jsonOut;
  std::vector<std::string> objects{"sphere", "plane"};
  app.add_option("--width", width)->capture_default_str();
  app.add_option("--height", height)->capture_default_str();
  app.add_option("--frames", frames, "GL frames timed per technique")->capture_default_str();
  app.add_option("--cpu-frames", cpuFrames, "CPU-twin frames timed per technique")->capture_default_str();
  app.add_option("--backend", backend, "osmesa | egl | egl-gl")->capture_default_str();
  app.add_option("--objects", objects)->delimiter(',');
  app.add_option("--json", jsonOut, "also write the figures to this JSON file");
  CLI11_PARSE(app, argc, argv);

  try {
    // A black environment: the frames hold the technique's light only.
    const Environment black = makeEnvironment(Image(64, 32, glm::vec3(0.0f)), 0, 0, "black");
    GlRenderer gl(backend);
    nlohmann::ordered_json results = nlohmann::ordered_json::array();
    std::printf("%dx%d, default light rig, %s; medians of %d GL / %d CPU frames, %d OpenMP threads\n", width, height,
                gl.description().c_str(), frames, cpuFrames, omp_get_max_threads());
    std::printf("%-8s %-20s %10s %10s %10s %9s %9s %9s\n", "object", "technique", "rel RMSE", "max/peak", "p99 rel",
                "GL ms", "CPU ms", "ref ms");
    for (const std::string& objectName : objects) {
      for (const Technique& t : techniques()) {
        if (!t.reference) continue;
        RenderJob job;
        job.technique = &t;
        job.params = ParamValues(t.params);
        job.object.kind = parseObjectKind(objectName);
        if (job.object.kind == ObjectKind::Plane) {
          job.object.center = glm::vec3(0, -1, 0);
          job.object.radius = 2.0f;
          job.camera = Camera{{0, 0.6f, 3.2f}, {0, -0.6f, 0}, 50};
        }
        job.width = width;
        job.height = height;
        job.env = &black;
        const Precomputed pre = precomputeFor(job);
        gl.prepare(job, pre);
        gl.draw();
        const double glMs = medianMs(frames, [&] { gl.draw(); });
        const Image gpu = gl.read();
        Image cpu;
        const double cpuMs = medianMs(cpuFrames, [&] { cpu = renderCpu(job, pre); });
        Image ref;
        const double refMs = medianMs(1, [&] { ref = renderCpu(job, pre, true); });
        const DiffStats e = errorOnObject(cpu, ref, job);
        const DiffStats g = errorOnObject(gpu, cpu, job);
        std::printf("%-8s %-20s %10.3g %10.3g %10.3g %9.2f %9.1f %9.0f\n", objectName.c_str(), t.name.c_str(),
                    e.relRmse, e.maxAbsOverPeak, e.p99Rel, glMs, cpuMs, refMs);
        results.push_back({{"object", objectName}, {"technique", t.name}, {"quantity", quantityName(t.quantity)},
                           {"width", width}, {"height", height}, {"object_pixels", e.pixels},
                           {"rel_rmse_vs_reference", e.relRmse}, {"max_abs_vs_reference", e.maxAbs},
                           {"max_abs_over_peak_vs_reference", e.maxAbsOverPeak}, {"p99_rel_vs_reference", e.p99Rel},
                           {"max_rel_vs_reference", e.maxRel}, {"display_rmse_vs_reference", e.displayRmse}, {"gpu_vs_cpu_rel_rmse", g.relRmse},
                           {"backend", backend}, {"device", gl.description()}, {"gl_ms", glMs}, {"cpu_ms", cpuMs},
                           {"reference_ms", refMs}, {"cpu_threads", omp_get_max_threads()}});
        // The same reference against other settings of the technique's parameters.
        for (const auto& [param, value] : variants(t)) {
          RenderJob v = job;
          v.params.set(param, value);
          const DiffStats ev = errorOnObject(renderCpu(v, precomputeFor(v)), ref, v);
          const std::string label = "  " + param + "=" + formatValue(value);
          std::printf("%-8s %-20s %10.3g %10.3g %10.3g\n", "", label.c_str(), ev.relRmse, ev.maxAbsOverPeak, ev.p99Rel);
          results.push_back({{"object", objectName}, {"technique", t.name}, {param, formatValue(value)},
                             {"rel_rmse_vs_reference", ev.relRmse}, {"max_abs_vs_reference", ev.maxAbs},
                             {"p99_rel_vs_reference", ev.p99Rel}});
        }
      }
    }
    printSeedSweep(results);
    if (!jsonOut.empty()) {
      std::ofstream(jsonOut) << results.dump(2) << "\n";
      std::printf("wrote %s\n", jsonOut.c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
