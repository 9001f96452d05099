#include "render/frame.h"

#include "core/backends.h"
#include "core/error.h"
#include "core/timing.h"
#include "render/cpu_renderer.h"
#include "render/gl_renderer.h"

namespace shadelab {

Precomputed precomputeFor(const RenderJob& job) {
  return job.technique->prepare(*job.env, job.params);
}

const PrecomputeCache::Made& PrecomputeCache::get(const RenderJob& job) {
  const std::string key = job.technique->precomputeKey(job.params);
  auto it = made_.find(key);
  if (it != made_.end()) return it->second;
  const double t0 = wallMs();
  Precomputed pre = precomputeFor(job);
  return made_.emplace(key, Made{std::move(pre), wallMs() - t0}).first->second;
}

std::vector<Light> shadedLights(const RenderJob& job) { return job.technique->lights.filter(job.lights); }

Image renderOn(const std::string& backend, const RenderJob& job) {
  const Precomputed pre = precomputeFor(job);
  if (backend == "cpu" || backend == "reference") return renderCpu(job, pre, backend == "reference");
  if (!isGlBackend(backend)) throw Error("unknown backend '" + backend + "' (known: " + backendNames(Backends::All) + ")");
  GlRenderer r(backend);
  return r.render(job, pre);
}

}  // namespace shadelab
