#include "render/frame.h"

#include "core/backends.h"
#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/gl_renderer.h"

namespace shadelab {

Precomputed precomputeFor(const RenderJob& job) {
  return job.technique->prepare(*job.env, job.params);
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
