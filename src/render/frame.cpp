#include "render/frame.h"

#include <omp.h>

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

Renderer::Renderer(const std::string& backend) : backend_(backend) {
  if (isGlBackend(backend_)) {
    gl_ = std::make_unique<GlRenderer>(backend_);
    description_ = gl_->description();
  } else if (backend_ == "cpu") {
    description_ = "cpu: C++ twin, " + std::to_string(omp_get_max_threads()) + " OpenMP threads";
  } else if (backend_ == "reference") {
    description_ = "reference: exact integration on the CPU";
  } else {
    throw Error("unknown backend '" + backend_ + "' (known: " + backendNames(Backends::All) + ")");
  }
}

Renderer::~Renderer() = default;

Image Renderer::render(const RenderJob& job, const Precomputed& pre) {
  // An exact technique is its own reference.
  const bool reference = backend_ == "reference" && job.technique->reference;
  return gl_ ? gl_->render(job, pre) : renderCpu(job, pre, reference);
}

}  // namespace shadelab
