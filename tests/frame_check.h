// A GPU frame judged against its CPU twin as the lab judges one (core/diff.h's one rule): the
// object's pixels by the technique's tolerance, the rest of the frame (the environment, drawn
// lights) by the background lookup's (technique/registry.h: backgroundTolerance()).
#pragma once
#include <string>

#include "core/diff.h"
#include "render/job.h"
#include "technique/registry.h"

namespace shadelab::test {

struct FrameVerdict {
  DiffStats object, background;
  Verdict objectVerdict, backgroundVerdict;
  bool accepted() const { return objectVerdict.accepted() && backgroundVerdict.accepted(); }
  std::string why() const { return "object: " + objectVerdict.why() + "; background: " + backgroundVerdict.why(); }
};

inline FrameVerdict judgeFrame(const Image& gpu, const Image& cpu, const RenderJob& job, const Tolerance& tol) {
  const PixelMask object = surfaceMask(job);
  PixelMask background = object;
  for (uint8_t& on : background.on) on = !on;
  FrameVerdict v;
  v.object = diffImages(gpu, cpu, DiffOptions{&object, std::nullopt});
  v.background = diffImages(gpu, cpu, DiffOptions{&background, std::nullopt});
  v.objectVerdict = tol.accepts(v.object);
  v.backgroundVerdict = backgroundTolerance().accepts(v.background);
  return v;
}

}  // namespace shadelab::test
