#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/progress.h"
#include "core/limits.h"
#include "scene/lights/sphere.h"
#include "core/timing.h"
#include "core/conventions.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "report/bench_doc.h"
#include "report/reference_cache.h"
#include "report/benchmarks.h"
#include "report/sweep.h"
#include "technique/registry.h"

namespace shadelab::report {

namespace {

// Over the pixels that see the object only (the background is not the technique's).
DiffStats errorOnObject(const Image& a, const Image& ref, const PixelMask& mask) {
  return diffImages(a, ref, DiffOptions{&mask, DisplaySpec{}});
}

// The seed's sphere formula against the exact one as the sphere sinks below the horizon:
// E_seed / E_exact - 1 at angles theta of its centre from the normal.
void seedSweep(BenchDoc& doc) {
  const double pi = conv::kPiD;
  const double thetas[] = {0, 45, 70, 80, 85, 90, 95, 100, 110};
  for (double sigmaDeg : {5.0, 15.0, 30.0, 45.0}) {
    const double s2 = std::pow(std::sin(sigmaDeg * pi / 180), 2);
    for (double t : thetas) {
      const double c = std::cos(t * pi / 180), exact = sphereIrradianceExact(s2, c), seed = pi * s2 * std::max(c, 0.0);
      const double rel = exact > 0 ? seed / exact - 1.0 : 0.0;
      doc.add("sphere_seed", {{"technique", "sphere-light-seed"}, {"against", "sphere-light-exact"}, {"sigma_deg", sigmaDeg},
                              {"theta_deg", t}, {"seed_over_exact_minus_1", rel}, {"exact_over_radiance", exact}});
    }
  }
}

}  // namespace

BenchDoc runLightsBench(const LightsBenchOptions& o) {
  limits::checkOutputSize("--width " + std::to_string(o.width) + " --height " + std::to_string(o.height), o.width, o.height);
  // A black environment: the frames hold the technique's light only.
  const Environment black = makeEnvironment(Image(64, 32, glm::vec3(0.0f)), 0, 0, "black");
  GlRenderer gl(o.backend);
  BenchDoc doc("lights", "how far each lighting technique is from its exact reference, and what its frame costs");
  doc.settings() = {{"width", o.width}, {"height", o.height}, {"frames", o.frames}, {"cpu_frames", o.cpuFrames},
                    {"backend", o.backend}, {"objects", o.objects}, {"env", "black"}, {"lights", "the default rig"}};
  doc.notef("%dx%d, default light rig, %s; medians of %d GL / %d CPU frames, %d OpenMP threads", o.width, o.height,
            gl.description().c_str(), o.frames, o.cpuFrames, omp_get_max_threads());
  doc.show("errors", "each technique at its defaults (param empty) and at each sweep value against its exact reference",
           {"object", "technique", "param", "value", "rel_rmse", "max_abs_over_peak", "p99_rel", "ref_rel_rmse", "gl_ms", "cpu_ms",
            "reference_ms"});
  doc.show("sphere_seed", "sphere-light-seed against the exact irradiance as the light sinks below the horizon "
                          "(exact_over_radiance 0: the light wholly below)",
           {"sigma_deg", "theta_deg", "seed_over_exact_minus_1", "exact_over_radiance"});
  // Techniques lit by the rig alone (their registry row: no environment at the defaults); the
  // others are measured under an environment by the sweep (`shadelab bench`).
  auto measured = [](const Technique& t) { return t.reference && !t.environment.needed(ParamValues(t.params)); };
  ProgressLine progress("bench lights", o.objects.size() * size_t(std::count_if(techniques().begin(), techniques().end(), measured)));
  for (const std::string& objectName : o.objects) {
    const ObjectKind kind = parseObjectKind(objectName);
    for (const Technique& t : techniques()) {
      if (!measured(t)) continue;
      RenderJob job;
      job.technique = &t;
      job.params = ParamValues(t.params);
      job.object.kind = kind;
      if (kind == ObjectKind::Plane) {
        job.object.center = glm::vec3(0, -1, 0);
        job.object.radius = 2.0f;
        job.camera = Camera{{0, 0.6f, 3.2f}, {0, -0.6f, 0}, 50};
      }
      job.width = o.width, job.height = o.height;
      job.env = &black;
      const Precomputed pre = precomputeFor(job);
      gl.prepare(job, pre);
      gl.draw();
      const double glMs = medianMs(o.frames, [&] { gl.draw(); });
      const Image gpu = gl.read();
      Image cpu;
      const double cpuMs = medianMs(o.cpuFrames, [&] { cpu = renderCpu(job, pre); });
      // The reference and its own error, as the sweep measures them (report/reference_cache.h).
      bool cached = false;
      const CachedReference r = [&] {
        auto tm = progress.time("references");
        return referenceFor(job, [&] { return pre; }, "", cached);
      }();
      const Image& ref = r.reference;
      const PixelMask mask = surfaceMask(job);
      const DiffStats e = errorOnObject(cpu, ref, mask), g = errorOnObject(gpu, cpu, mask);
      const DiffStats own = referenceOwnError(r, mask, DisplaySpec{});
      Json row = {{"object", objectName}, {"technique", t.name}, {"param", ""}, {"value", ""},
                  {"quantity", quantityName(t.quantity)}, {"against", "the technique's exact reference (CPU)"},
                  {"width", o.width}, {"height", o.height}};
      row.update(diffFields(e));
      row.update(Json{{"reference_quality", kReferenceQuality}, {"ref_pixels", own.pixels}, {"ref_rel_rmse", own.relRmse},
                      {"ref_p99_rel", own.p99Rel}, {"ref_display_rmse", own.displayRmse},
                      {"gl_vs_cpu_rel_rmse", g.relRmse}, {"backend", o.backend}, {"device", gl.description()},
                      {"gl_ms", glMs}, {"cpu_ms", cpuMs}, {"reference_ms", r.renderMs}});
      doc.add("errors", row);
      // The same reference against the registry's sweep of each parameter (the sweep's own cases);
      // a material sweep changes the reference itself and is left to `shadelab bench`.
      for (const SweepCase& sc : sweepCases(t, job.params)) {
        if (sc.param.empty() || sc.changesReference) continue;
        RenderJob v = job;
        v.params = sc.params;
        const DiffStats ev = errorOnObject(renderCpu(v, precomputeFor(v)), ref, mask);
        Json vr = {{"object", objectName}, {"technique", t.name}, {"param", sc.param}, {"value", sc.value},
                   {"quantity", quantityName(t.quantity)}, {"against", "the technique's exact reference (CPU)"}};
        vr.update(diffFields(ev));
        doc.add("errors", vr);
      }
      progress.step(objectName + " " + t.name);
    }
  }
  progress.finish();
  seedSweep(doc);
  return doc;
}

}  // namespace shadelab::report
