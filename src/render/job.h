// The one path from a config to a render job (render, compare, eval, bench, advise, view), and
// the pixels an error figure is measured over.
#pragma once
#include "config/config.h"
#include "config/config_keys.h"
#include "core/diff.h"
#include "render/cpu_renderer.h"

namespace shadelab {

// The sample multiplier of the reference that `bench` and `compare --against reference` measure
// against, and how `bench` measures that reference's own error: its difference from the
// reference at kCheckQuality (four times the samples or nodes) on every kCheckStride-th pixel of
// every kCheckStride-th row (a sixteenth of the pixels: the check costs a quarter of the
// reference, not four times it).
inline constexpr int kReferenceQuality = 1;
inline constexpr int kCheckQuality = 4;
inline constexpr int kCheckStride = 4;

// The pixels of m on that lattice.
PixelMask onLattice(const PixelMask& m, int stride);

// The config's scene for technique t: its parameters, camera, object, lights, output size and
// the environment (which must outlive the job). Callers may then change what they own (the
// bench its frame size, the app its orbit camera and edited parameters).
RenderJob jobFromConfig(const LabConfig& c, const Technique& t, const Environment& env);

// What the job holds of the config's own keys (config_keys.h: ConfigKey::jobValue reads it).
inline JobScene jobScene(const RenderJob& j) { return {j.camera, j.object, *j.env, j.width, j.height, j.drawLights}; }

// The pixels whose centre ray hits the object: the CPU ray cast both render paths do
// (renderPixel() in cpu_renderer.cpp and glsl/common/frame_fs.glsl).
PixelMask surfaceMask(const RenderJob& job);

// Where the technique is outside its domain over the pixels of m (technique.h: DomainCase): per
// light and case, how many pixels, in the order first met.
struct DomainCount {
  int light;
  const DomainCase* domainCase;
  size_t pixels;
};
std::vector<DomainCount> domainCounts(const RenderJob& job, const PixelMask& m);

// The display a config's PNGs are seen through.
inline DisplaySpec displayOf(const LabConfig& c) { return {c.output.exposure, c.output.tonemap}; }

}  // namespace shadelab
