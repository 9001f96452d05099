// The CPU twin path: the same per-pixel program as glsl/common/frame_fs.glsl, in parallel, and
// one pixel at a time for renders that choose their own pixel order (the app's progressive
// reference).
#pragma once
#include "render/frame.h"

namespace shadelab {

// reference = true renders the technique's exact reference instead (throws Error if none).
Image renderCpu(const RenderJob& job, const Precomputed& pre, bool reference = false);
// renderCpu() on the pixels (x, y) with x and y multiples of stride only; the others are black.
Image renderCpuLattice(const RenderJob& job, const Precomputed& pre, bool reference, int stride);

// renderCpu() one pixel at a time.
class CpuFrame {
 public:
  // job and pre must outlive this (the shader reads them). reference: the exact reference.
  CpuFrame(const RenderJob& job, const Precomputed& pre, bool reference);
  glm::vec3 pixel(int x, int y) const;  // the radiance at pixel (x, y), row 0 at the top

 private:
  const RenderJob& job_;
  CameraFrame frame_;
  std::vector<Light> lights_;  // shadedLights(job_)
  CpuShader shade_;
  float toRadiance_;
};

}  // namespace shadelab
