// render/frame.h's Renderer, the one path `render` and `compare` draw with: a backend by name, an
// unknown one refused naming the known, "reference" as the technique's exact reference (an exact
// technique's own frame), and one GL context that renders job after job as a fresh one would.
#include <doctest/doctest.h>

#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

RenderJob smallJob(const std::string& technique, const Environment& env) {
  RenderJob j;
  j.technique = &findTechnique(technique);
  j.params = ParamValues(j.technique->params);
  j.width = 32;
  j.height = 18;
  j.env = &env;
  return j;
}

}  // namespace

TEST_CASE("renderer: a backend by name - an unknown one refused - reference is the exact technique's own frame") {
  CHECK_THROWS_WITH_AS(Renderer("nope"), doctest::Contains("unknown backend 'nope' (known: "), Error);
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.25f)), 0, 0, "grey");
  Renderer cpu("cpu"), reference("reference");
  CHECK(cpu.backend() == "cpu");
  CHECK(reference.description() == "reference: exact integration on the CPU");
  // An exact technique (no reference of its own) is its own reference: the twin's frame.
  const RenderJob exact = smallJob("lambert-directional", env);
  REQUIRE(!exact.technique->reference);
  const Precomputed none = precomputeFor(exact);
  CHECK(reference.render(exact, none).pixels == renderCpu(exact, none).pixels);
  // One with a reference: "reference" draws that, and "cpu" the twin, which differs from it.
  const RenderJob seed = smallJob("sphere-light-seed", env);
  REQUIRE(bool(seed.technique->reference));
  const Precomputed pre = precomputeFor(seed);
  const Image ref = reference.render(seed, pre);
  CHECK(ref.pixels == renderCpu(seed, pre, true).pixels);
  CHECK(cpu.render(seed, pre).pixels == renderCpu(seed, pre).pixels);
  CHECK(ref.pixels != cpu.render(seed, pre).pixels);
}

TEST_CASE("renderer: one GL context renders job after job as a fresh context does") {
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.25f)), 0, 0, "grey");
  Renderer gl("osmesa");
  CHECK(gl.description() == GlRenderer("osmesa").description());
  for (const char* name : {"lambert-directional", "sphere-light-seed", "lambert-directional"}) {
    CAPTURE(name);
    const RenderJob job = smallJob(name, env);
    const Precomputed pre = precomputeFor(job);
    CHECK(gl.render(job, pre).pixels == GlRenderer("osmesa").render(job, pre).pixels);
  }
}
