// shadelab-web-tool: the native half of the browser build (app/web).
//   pack IN OUT           an image (the shipped EXRs) as a packed .slh (half) or .slf file
//   diff CONFIG WEB NATIVE [--set k=v]...
//                         the page's read-back against `shadelab render`'s EXR of the same config,
//                         over the object's pixels (render/job.h), one JSON line of figures
//   reference CONFIG OUT QUALITY [--set k=v]...
//                         the technique's exact reference (the CPU's, as `compare --against reference`
//                         at --reference-quality QUALITY) as a linear image: what another renderer's frame
//                         is diffed with (bench/peers/run.py)
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "render/job.h"
#include "scene/band_limit.h"
#include "technique/registry.h"

using namespace shadelab;

static int usage() {
  std::fprintf(stderr, "usage: shadelab-web-tool pack IN OUT | diff CONFIG WEB_IMAGE NATIVE_IMAGE [--set key=value]... | "
                       "reference CONFIG OUT QUALITY [--set key=value]...\n");
  return 2;
}

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 3 && a[0] == "pack") {
      writeExr(readImage(a[1]), a[2]);  // the extension (.slh/.slf) picks the packed codec
      return 0;
    }
    std::vector<std::string> sets;
    for (size_t i = 4; i < a.size(); ++i) {
      if (a[i] != "--set" || i + 1 >= a.size()) return usage();
      sets.push_back(a[++i]);
    }
    if (a.size() >= 4 && a[0] == "reference") {
      const LabConfig c = loadConfig(a[1], sets, registryCatalog());
      const Technique& t = findTechnique(c.technique);
      if (!t.reference) throw Error("technique '" + c.technique + "' has no reference (its CPU twin is exact)");
      char* end = nullptr;  // before the map and the precompute are made
      const long q = std::strtol(a[3].c_str(), &end, 10);
      if (*end != '\0' || q < 1 || q > 64) throw Error("QUALITY '" + a[3] + "': an integer in [1, 64]");
      const Environment env = loadEnvironment(c.environment);
      RenderJob job = jobFromConfig(c, t, env);
      const Precomputed pre = precomputeFor(job);
      job.referenceQuality = int(q);
      writeExr(renderCpu(job, pre, true), a[2]);
      return 0;
    }
    if (a.size() >= 4 && a[0] == "diff") {
      const LabConfig c = loadConfig(a[1], sets, registryCatalog());
      const Environment env = loadEnvironment(c.environment);
      const RenderJob job = jobFromConfig(c, findTechnique(c.technique), env);
      const Image web = readImage(a[2]), native = readImage(a[3]);
      if (web.width != native.width || web.height != native.height)
        throw Error(a[2] + ": " + std::to_string(web.width) + "x" + std::to_string(web.height) + ", " + a[3] + " is " +
                    std::to_string(native.width) + "x" + std::to_string(native.height));
      const PixelMask mask = surfaceMask(job);
      const DiffStats d = diffImages(web, native, DiffOptions{&mask, displayOf(c)});
      const nlohmann::ordered_json figures = {{"technique", c.technique}, {"pixels", d.pixels},         {"rel_rmse", d.relRmse},
                                              {"max_rel", d.maxRel},        {"p99_rel", d.p99Rel},        {"display_rmse", d.displayRmse},
                                              {"display_max", d.displayMax}};
      std::printf("%s\n", figures.dump().c_str());
      return 0;
    }
    return usage();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shadelab-web-tool: %s\n", e.what());
    return 1;
  }
}
