// One pixel at a time of the CPU path (renderCpu's per-pixel program), for renders that choose
// their own pixel order: the app's progressive reference.
#pragma once
#include "render/frame.h"

namespace shadelab {

class CpuFrame {
 public:
  // job and pre must outlive this (the shader reads them). reference: the exact reference.
  CpuFrame(const RenderJob& job, const Precomputed& pre, bool reference);
  glm::vec3 pixel(int x, int y) const;  // the radiance at pixel (x, y), row 0 at the top

 private:
  const RenderJob& job_;
  CameraFrame frame_;
  CpuShader shade_;
  float toRadiance_;
};

}  // namespace shadelab
