#include <omp.h>

#include <cstdio>
#include <string>

#include "core/progress.h"
#include "core/limits.h"
#include "core/timing.h"
#include "gl/resources.h"
#include "render/cpu_renderer.h"
#include "render/gl_renderer.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/precompute_store.h"
#include "technique/registry.h"

namespace shadelab::report {

BenchDoc runFrameBench(const FrameBenchOptions& o) {
  limits::checkOutputSize("--width " + std::to_string(o.width) + " --height " + std::to_string(o.height), o.width, o.height);
  const Environment environment = loadEnvironment(o.env, 0, 0);
  BenchDoc doc("frame", "how long one frame of each technique takes on each GL backend and on its CPU twin");
  doc.settings() = {{"width", o.width}, {"height", o.height}, {"frames", o.frames}, {"cpu_frames", o.cpuFrames},
                    {"warmup", o.warmup}, {"backends", o.backends}, {"env", o.env}};
  doc.notef("frame %dx%d, median of %d GL frames (after %d warm-up) and %d CPU frames, %d OpenMP threads", o.width, o.height,
            o.frames, o.warmup, o.cpuFrames, omp_get_max_threads());
  doc.show("frames", "each technique's frame against the trivial shader's (over_trivial) and its CPU twin's",
           {"backend", "technique", "gl_ms", "trivial_ms", "over_trivial", "cpu_ms", "cpu_over_gl", "cpu_mpix_per_s"});
  const double mpix = o.width * double(o.height) / 1e6;
  ProgressLine progress("bench frame", o.backends.size() * (techniques().size() + 1));
  // Only frames are timed here: precomputes come from the one precompute folder (precomputeCacheDir)
  // (the backends, and other commands on the same map, then share them).
  PrecomputeStore store(precomputeCacheDir());
  for (const std::string& backend : o.backends) {
    GlRenderer gl(backend);
    doc.note(backend + ": " + gl.description());
    // The floor of any full-screen pass: one multiply-add per pixel.
    gl.loader().setOverride("bench/trivial_fs.glsl", "out vec4 c;\nvoid main() { c = vec4(gl_FragCoord.xy * 1e-3, 0.5, 1.0); }\n");
    const gl::Api api = backend == "egl" ? gl::Api::Gles30 : gl::Api::Gl33Core;
    gl::Program trivial(gl.loader().load("common/fullscreen_vs.glsl", api), gl.loader().load("bench/trivial_fs.glsl", api));
    gl::FloatTarget target(o.width, o.height);
    gl::FullscreenTriangle tri;
    auto trivialFrame = [&] {
      target.bind();
      gl::useProgram(trivial.id());
      tri.draw();
      gl::finish();
    };
    for (int i = 0; i < o.warmup; ++i) trivialFrame();
    const double trivialMs = medianMs(o.frames, trivialFrame);
    auto measure = [&](const std::string& label, RenderJob job) {
      const Precomputed pre = [&] {
        auto t = progress.time("precomputes");
        return store.get(job).pre;
      }();
      double glMs, cpuMs;
      {
        auto t = progress.time("GL frames");
        gl.prepare(job, pre);
        for (int i = 0; i < o.warmup; ++i) gl.draw();
        glMs = medianMs(o.frames, [&] { gl.draw(); });
      }
      {
        auto t = progress.time("CPU frames");
        cpuMs = medianMs(o.cpuFrames, [&] { renderCpu(job, pre); });
      }
      progress.step(backend + " " + label);
      doc.add("frames", {{"technique", label}, {"backend", backend}, {"device", gl.description()}, {"width", o.width},
                         {"height", o.height}, {"gl_ms", glMs}, {"trivial_ms", trivialMs}, {"over_trivial", glMs / trivialMs},
                         {"cpu_ms", cpuMs}, {"cpu_over_gl", cpuMs / glMs}, {"cpu_mpix_per_s", mpix / (cpuMs * 1e-3)}});
    };
    auto jobOf = [&](const Technique& t) {
      RenderJob job;
      job.technique = &t;
      job.params = ParamValues(t.params);
      job.width = o.width, job.height = o.height;
      job.env = &environment;
      return job;
    };
    // The analytic scene's floor: camera rays and the environment behind them, no object in view
    // (what every technique's frame also pays).
    RenderJob background = jobOf(techniques().front());
    background.object.center = glm::vec3(0, -1e4f, 0);
    measure("(background only)", background);
    for (const Technique& t : techniques()) measure(t.name, jobOf(t));
  }
  progress.finish();
  return doc;
}

}  // namespace shadelab::report
