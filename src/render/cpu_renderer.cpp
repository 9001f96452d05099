#include <omp.h>

#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/job.h"

namespace shadelab {

// Frames of at least this many pixels are shaded by the OpenMP team (a 128x128 frame).
constexpr size_t kParallelPixels = 16384;

// Twin of renderPixel() in glsl/common/frame_fs.glsl.
static glm::vec3 renderPixel(const CameraFrame& f, const SceneObject& o, const Environment& env,
                             const CpuShader& shade, float toRadiance, glm::vec2 pixel, std::span<const Light> drawn) {
  const glm::vec3 rd = cameraRay(f, pixel);
  float t;
  const bool hit = intersectObject(o, f.origin, rd, t);
  glm::vec3 light;
  if (!drawn.empty() && nearestLightSurface(drawn, f.origin, rd, hit ? t : 1e30f, light)) return light;
  if (hit) return toRadiance * shade(surfaceAt(o, f, pixel, rd, t));
  const glm::vec3 rdx = cameraRay(f, pixel + glm::vec2(1.0f, 0.0f));
  const glm::vec3 rdy = cameraRay(f, pixel + glm::vec2(0.0f, 1.0f));
  return env.environmentRadiance(rd, rdx - rd, rdy - rd);
}

Image renderCpu(const RenderJob& job, const Precomputed& pre, bool reference) {
  const Technique& t = *job.technique;
  if (reference && !t.reference) throw Error("technique '" + t.name + "' is exact: it has no separate reference");
  const CameraFrame f = cameraFrame(job.camera, job.width, job.height);
  const std::vector<Light> lights = shadedLights(job);
  const CpuShader shade = (reference ? t.reference : t.cpu)(ShadeInputs{job.params, pre, *job.env, lights, job.referenceQuality});
  const float toRadiance = quantityToRadiance(t.quantity);
  const std::span<const Light> drawn = job.drawLights ? std::span<const Light>(lights) : std::span<const Light>();
  Image img(job.width, job.height);
  // A small frame of a twin (a 64x36 preview: ~1 ms on one core) is done before a second
  // thread would start: on a loaded machine the team's start and its spinning barrier cost
  // tens of ms (measured: 46 ms with 2 threads against 1 ms with one, at a load of 10).
  const bool parallel = reference || size_t(job.width) * job.height >= kParallelPixels;
  // A reference's rows cost far more across the object's rim than its centre's (or the background's):
  // a row a chunk, so the last chunks leave less of a thread idle.
  const int rowsPerChunk = reference ? 1 : 4;
#pragma omp parallel for schedule(dynamic, rowsPerChunk) if (parallel)
  for (int y = 0; y < job.height; ++y)
    for (int x = 0; x < job.width; ++x)
      img.at(x, y) = renderPixel(f, job.object, *job.env, shade, toRadiance, glm::vec2(x + 0.5f, y + 0.5f), drawn);
  return img;
}

CpuFrame::CpuFrame(const RenderJob& job, const Precomputed& pre, bool reference)
    : job_(job), frame_(cameraFrame(job.camera, job.width, job.height)), toRadiance_(quantityToRadiance(job.technique->quantity)) {
  const Technique& t = *job.technique;
  if (reference && !t.reference) throw Error("technique '" + t.name + "' is exact: it has no separate reference");
  lights_ = shadedLights(job);
  shade_ = (reference ? t.reference : t.cpu)(ShadeInputs{job.params, pre, *job.env, lights_, job.referenceQuality});
}

glm::vec3 CpuFrame::pixel(int x, int y) const {
  const std::span<const Light> drawn = job_.drawLights ? std::span<const Light>(lights_) : std::span<const Light>();
  return renderPixel(frame_, job_.object, *job_.env, shade_, toRadiance_, glm::vec2(x + 0.5f, y + 0.5f), drawn);
}

// Every stride-th pixel only: the bench checks a reference's own error on a lattice.
Image renderCpuLattice(const RenderJob& job, const Precomputed& pre, bool reference, int stride) {
  const CpuFrame frame(job, pre, reference);
  Image img(job.width, job.height);
#pragma omp parallel for schedule(dynamic, 1)
  for (int y = 0; y < job.height; y += stride)
    for (int x = 0; x < job.width; x += stride) img.at(x, y) = frame.pixel(x, y);
  return img;
}

}  // namespace shadelab
