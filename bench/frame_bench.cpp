// Frame-time benchmark: every registered technique and a trivial full-screen shader on the GL
// backends, and the CPU twin on the same frame. Medians of several frames, ratios from the
// same run (the machine is shared and noisy). Run: build/shadelab-bench [--size WxH] ...
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "gl/resources.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/cpu_renderer.h"
#include "technique/registry.h"

using namespace shadelab;
using Clock = std::chrono::steady_clock;

static double medianMs(int runs, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

int main(int argc, char** argv) {
  CLI::App app{"shadelab frame-time benchmark (medians; warm-up frames not counted)"};
  int width = 1280, height = 720, frames = 15, cpuFrames = 5, warmup = 3;
  std::vector<std::string> backends{"osmesa", "egl"};
  std::string env = std::string(SHADELAB_SOURCE_DIR) + "/media/world/city.exr", jsonOut;
  app.add_option("--width", width)->capture_default_str();
  app.add_option("--height", height)->capture_default_str();
  app.add_option("--frames", frames, "GL frames timed per technique")->capture_default_str();
  app.add_option("--cpu-frames", cpuFrames, "CPU-twin frames timed per technique")->capture_default_str();
  app.add_option("--backends", backends)->delimiter(',');
  app.add_option("--env", env)->capture_default_str();
  app.add_option("--json", jsonOut, "also write the figures to this JSON file");
  CLI11_PARSE(app, argc, argv);

  try {
    const Environment environment = loadEnvironment(env, 0, 0);
    nlohmann::ordered_json results = nlohmann::ordered_json::array();
    std::printf("frame %dx%d, median of %d GL frames (after %d warm-up) and %d CPU frames, %d OpenMP threads\n",
                width, height, frames, warmup, cpuFrames, omp_get_max_threads());
    for (const std::string& backend : backends) {
      GlRenderer gl(backend);
      std::printf("\n%s\n", gl.description().c_str());
      // Trivial shader: one multiply-add per pixel, the floor of any full-screen pass.
      gl.loader().setOverride("bench/trivial_fs.glsl",
                              "out vec4 c;\nvoid main() { c = vec4(gl_FragCoord.xy * 1e-3, 0.5, 1.0); }\n");
      gl::Program trivial(gl.loader().load("common/fullscreen_vs.glsl", backend == "egl" ? gl::Api::Gles30 : gl::Api::Gl33Core),
                          gl.loader().load("bench/trivial_fs.glsl", backend == "egl" ? gl::Api::Gles30 : gl::Api::Gl33Core));
      gl::FloatTarget target(width, height);
      gl::FullscreenTriangle tri;
      auto trivialFrame = [&] {
        target.bind();
        gl::useProgram(trivial.id());
        tri.draw();
        gl::finish();
      };
      for (int i = 0; i < warmup; ++i) trivialFrame();
      const double trivialMs = medianMs(frames, trivialFrame);
      std::printf("  %-22s %9s %9s %9s %12s %14s\n", "technique", "GL ms", "x trivial", "CPU ms", "CPU/GL time",
                  "CPU Mpix/s");
      std::printf("  %-22s %9.2f %9.2f %9s %12s %14s\n", "(trivial shader)", trivialMs, 1.0, "-", "-", "-");
      // Baseline 2: the analytic scene's floor, camera rays and the environment behind them
      // with no object in view (what every technique's frame also pays).
      {
        RenderJob job;
        job.technique = &techniques().front();
        job.params = ParamValues(job.technique->params);
        job.object.center = glm::vec3(0, -1e4f, 0);
        job.width = width;
        job.height = height;
        job.env = &environment;
        gl.prepare(job, precomputeFor(job));
        for (int i = 0; i < warmup; ++i) gl.draw();
        const double bgMs = medianMs(frames, [&] { gl.draw(); });
        const double cpuMs = medianMs(cpuFrames, [&] { renderCpu(job, {}); });
        std::printf("  %-22s %9.2f %9.2f %9.2f %12.2f %14.1f\n", "(background only)", bgMs, bgMs / trivialMs, cpuMs,
                    cpuMs / bgMs, width * double(height) / (cpuMs * 1e3));
        results.push_back({{"backend", backend}, {"technique", "(background only)"}, {"gl_ms", bgMs},
                           {"trivial_ms", trivialMs}, {"ratio_to_trivial", bgMs / trivialMs}, {"cpu_ms", cpuMs}});
      }
      for (const Technique& t : techniques()) {
        RenderJob job;
        job.technique = &t;
        job.params = ParamValues(t.params);
        job.width = width;
        job.height = height;
        job.env = &environment;
        const Precomputed pre = precomputeFor(job);
        gl.prepare(job, pre);
        for (int i = 0; i < warmup; ++i) gl.draw();
        const double glMs = medianMs(frames, [&] { gl.draw(); });
        const double cpuMs = medianMs(cpuFrames, [&] { renderCpu(job, pre); });
        const double mpix = width * double(height) / (cpuMs * 1e3);
        std::printf("  %-22s %9.2f %9.2f %9.2f %12.2f %14.1f\n", t.name.c_str(), glMs, glMs / trivialMs, cpuMs,
                    cpuMs / glMs, mpix);
        results.push_back({{"backend", backend}, {"device", gl.description()}, {"technique", t.name},
                           {"width", width}, {"height", height}, {"gl_ms", glMs}, {"trivial_ms", trivialMs},
                           {"ratio_to_trivial", glMs / trivialMs}, {"cpu_ms", cpuMs}, {"cpu_over_gl", cpuMs / glMs},
                           {"cpu_threads", omp_get_max_threads()}});
      }
    }
    if (!jsonOut.empty()) {
      std::ofstream(jsonOut) << results.dump(2) << "\n";
      std::printf("\nwrote %s\n", jsonOut.c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
