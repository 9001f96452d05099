#include <omp.h>

#include <algorithm>
#include <cstdio>

#include "core/progress.h"
#include "core/timing.h"
#include "render/job.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "technique/registry.h"

namespace shadelab::report {

namespace {

// One technique per way a reference is made (the rows of docs/measuring.md's reference table),
// each lit as its kind needs: the environment kinds under the config's map, the light kinds
// under one light of each shape in front of the sphere, above its horizon and straddling it.
struct ReferenceCase {
  const char* kind;
  const char* technique;
  std::vector<std::string> overrides;
};

const char* const kRect = "lights=[{kind='rect', position=[1.2, 1.4, 1.5], half_u=[0, 0.4, 0], half_v=[0.5, 0, -0.3], radiance=5.0}]";
const char* const kSphere = "lights=[{kind='sphere', position=[1.6, 1.4, 1.2], radius=0.35, radiance=10.0}]";
const char* const kDisc = "lights=[{kind='disc', position=[0.0, 2.2, 0.3], radius=0.5, normal=[0, -1, 0], radiance=4.0}]";
const char* const kTube = "lights=[{kind='tube', ends=[[-1.2, 1.6, 1.0], [1.2, 1.6, 1.0]], radius=0.1, radiance=5.0}]";
const char* const kPolygon = "lights=[{kind='polygon', vertices=[[-0.5, 2.0, 1.4], [0.6, 2.0, 1.3], [0.2, 1.3, 1.9]], two_sided=true, radiance=5.0}]";
const char* const kPoint = "lights=[{kind='point', position=[1.6, 1.4, 1.2], intensity=3.0}]";

std::vector<ReferenceCase> defaultCases() {
  return {
      {"mirror footprint", "equirect-mirror", {}},
      {"irradiance (environment)", "sh-irradiance", {}},
      {"ambient reflectance", "ambient-reflectance", {}},
      {"glossy lobe (environment)", "glossy-cube", {}},
      {"GGX full integral (environment)", "ggx-split-sum", {}},
      {"lambert, the rig", "lambert", {}},
      {"phong, sphere", "phong", {kSphere}},
      {"blinn-phong, disc", "blinn-phong", {kDisc}},
      {"ggx, the rig", "ggx", {}},
      {"ggx, rect (ltc)", "ltc", {kRect}},
      {"ggx, sphere (representative point)", "representative-point", {kSphere}},
      {"ggx, tube (representative point)", "representative-point", {kTube}},
      {"ggx, polygon", "ggx", {kPolygon}},
      {"ggx, point", "ggx", {kPoint}},
  };
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

BenchDoc runReferencesBench(const ReferencesBenchOptions& o) {
  std::vector<ReferenceCase> cases;
  if (o.techniques.empty()) cases = defaultCases();
  for (const std::string& name : o.techniques) {
    const Technique& t = findTechnique(name);
    if (!t.reference) throw Error("bench references -t " + name + ": " + name + " is exact (it has no reference to time)");
    cases.push_back({"as configured", t.name.c_str(), {}});
  }
  BenchDoc doc("references", "what each kind of reference costs a pixel, and how exact it is");
  doc.settings() = {{"config", o.config}, {"width", o.width}, {"height", o.height}, {"runs", o.runs}};
  doc.notef("references: %dx%d, %s; twin: median of %d runs; %d OpenMP threads; precompute excluded", o.width, o.height,
            o.config.c_str(), o.runs, omp_get_max_threads());
  doc.show("references", "each kind of reference (case) against its technique's CPU twin, and its own error",
           {"case", "technique", "pixels", "reference_us_per_pixel", "twin_us_per_pixel", "over_twin", "ref_rel_rmse"});
  ProgressLine progress("bench references", cases.size());
  for (const ReferenceCase& rc : cases) {
    std::vector<std::string> overrides = rc.overrides;
    overrides.push_back(std::string("technique.name='") + rc.technique + "'");
    overrides.push_back("output.width=" + std::to_string(o.width));
    overrides.push_back("output.height=" + std::to_string(o.height));
    if (!o.env.empty()) overrides.push_back("environment.file='" + o.env + "'");
    const LabConfig c = loadConfig(o.config, overrides, registryCatalog());
    const Technique& t = findTechnique(rc.technique);
    const Environment env = t.environment.needed(c.params.at(t.name)) ? loadEnvironment(c.environment) : placeholderEnvironment(t.name);
    RenderJob job = jobFromConfig(c, t, env);
    const Precomputed pre = t.prepare(env, job.params);
    const PixelMask mask = surfaceMask(job);
    const size_t pixels = mask.count();
    std::vector<double> twin;
    for (int r = 0; r < o.runs; ++r) {
      const double t0 = wallMs();
      renderCpu(job, pre, false);
      twin.push_back(wallMs() - t0);
    }
    job.referenceQuality = kReferenceQuality;
    const double r0 = wallMs();
    const Image ref = renderCpu(job, pre, true);
    const double refMs = wallMs() - r0;
    job.referenceQuality = kCheckQuality;
    const Image check = renderCpuLattice(job, pre, true, kCheckStride);
    const PixelMask lattice = onLattice(mask, kCheckStride);
    const DiffStats own = diffImages(ref, check, DiffOptions{&lattice, displayOf(c)});
    const double refUs = refMs * 1e3 / std::max<size_t>(pixels, 1), twinUs = medianOf(twin) * 1e3 / std::max<size_t>(pixels, 1);
    doc.add("references", {{"case", rc.kind}, {"technique", rc.technique}, {"pixels", pixels}, {"reference_ms", refMs},
                           {"cpu_ms", medianOf(twin)}, {"reference_us_per_pixel", refUs}, {"twin_us_per_pixel", twinUs},
                           {"over_twin", refUs / std::max(twinUs, 1e-9)}, {"ref_rel_rmse", own.relRmse},
                           {"ref_p99_rel", own.p99Rel}, {"ref_display_rmse", own.displayRmse}});
    progress.step(std::string(rc.technique) + " (" + rc.kind + ")");
  }
  return doc;
}

}  // namespace shadelab::report
