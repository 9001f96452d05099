// One frame of a technique: the job (technique, parameters, scene, size) that both render paths
// take, its precompute step, and rendering it on any backend of core/backends.h (Renderer). The
// paths themselves: render/cpu_renderer.h (the CPU twin) and render/gl_renderer.h (a GL backend).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/backends.h"
#include "core/image.h"
#include "scene/environment.h"
#include "scene/lights.h"
#include "scene/scene.h"
#include "technique/technique.h"

namespace shadelab {

struct RenderJob {
  const Technique* technique = nullptr;
  ParamValues params;
  Camera camera;
  SceneObject object;
  int width = 640, height = 360;
  const Environment* env = nullptr;
  std::vector<Light> lights = defaultLightRig();  // at most kMaxLights; the config's [[lights]]
  int referenceQuality = 1;  // passed to the reference (ShadeInputs::referenceQuality)
  bool drawLights = false;   // draw the shaded lights as emissive shapes (nearestLightSurface)
};

// The job's lights that its technique shades (Technique::lights): what both render paths shade,
// integrate in the reference and draw.
std::vector<Light> shadedLights(const RenderJob& job);

// Runs the technique's precompute step (empty when it has none).
Precomputed precomputeFor(const RenderJob& job);

// One precompute per key (Technique::precomputeKey) for jobs of one technique and environment:
// jobs that differ only in what the precompute does not read (or in their scene) share it, and
// the time it took when it was made.
class PrecomputeCache {
 public:
  struct Made {
    Precomputed pre;
    double ms = 0;  // wall time of the precompute when it was made
  };
  const Made& get(const RenderJob& job);
  size_t size() const { return made_.size(); }  // precomputes made so far

 private:
  std::map<std::string, Made> made_;
};

class GlRenderer;

// Frames on one backend of core/backends.h, by name: "cpu" (the C++ twin), "reference" (the
// technique's exact reference on the CPU; an exact technique is its own) or a GL one, whose one
// context renders every job given (a context per frame would cost more than most frames).
class Renderer {
 public:
  explicit Renderer(const std::string& backend);  // throws Error for an unknown name, naming the known
  ~Renderer();
  Image render(const RenderJob& job, const Precomputed& pre);
  const std::string& backend() const { return backend_; }
  const std::string& description() const { return description_; }  // what renders, as render and compare print it

 private:
  std::string backend_, description_;
  std::unique_ptr<GlRenderer> gl_;
};

}  // namespace shadelab
