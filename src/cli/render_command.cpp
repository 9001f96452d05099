#include "cli/render_command.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cli/background_write.h"
#include "cli/cache_flags.h"
#include "cli/scene_flags.h"
#include "core/error.h"
#include "core/image_codec.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "render/frame.h"
#include "render/job.h"
#include "report/precompute_store.h"
#include "scene/band_limit.h"

namespace shadelab::cli {
namespace fs = std::filesystem;

namespace {

int cmdRender(const SceneFlags& f, const std::string& out, const PrecomputeCacheFlags& cache) {
  const LabConfig c = f.load();
  const auto ts = selected(c);
  if (out.empty()) throw Error("-o was given an empty value");
  const fs::path o(out);
  const std::string ext = o.extension().string();
  const bool single = ext == ".png" || ext == ".exr";
  if (single && ts.size() != 1) throw Error("-o " + out + ": one file takes one technique; give a folder for 'all'");
  if (!single && !ext.empty() && !fs::is_directory(o))
    throw Error("-o " + out + ": expected a folder or a .png/.exr file name");
  // Every target is checked before any work (a device or FIFO there is refused now, not after
  // the render); files are written into the set's stage, all or none.
  OutputSet set(single ? o.parent_path().string() : out);
  auto filesOf = [&](const Technique& t) {
    std::vector<std::string> files;
    if (single) files.push_back(o.filename().string());
    else
      for (const std::string& fmt : c.output.formats) files.push_back(t.name + "-" + objectKindName(c.object) + "." + fmt);
    return files;
  };
  for (const Technique* t : ts)
    for (const std::string& file : filesOf(*t)) set.checkTarget(file);
  const Environment env = loadEnvironment(c.environment);
  Renderer r(c.backend);
  double ms = 0;  // precompute and render, not the writes
  // One technique at a time, its image written (in the background) and dropped while the next
  // renders (memory: two frames, whatever -t all holds).
  // -t all takes a while: a progress line (core/progress.h) and where the time went.
  std::optional<ProgressLine> progress;
  if (ts.size() > 1) progress.emplace("render", ts.size());
  report::PrecomputeStore store(cache.folder());  // the folder bench reads too
  BackgroundWrite writing;
  double waitS = 0;  // time spent waiting for a write to end: the writes' share not overlapped
  auto waitForWrite = [&] {
    const auto w0 = std::chrono::steady_clock::now();
    writing.finish();
    waitS += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  };
  for (const Technique* t : ts) {
    const auto t0 = std::chrono::steady_clock::now();
    const double waited = waitS;
    const RenderJob job = jobFor(c, *t, env);
    // A precompute made here is timed alone (bench reports the time it took when made): the
    // write in flight ends first.
    const Precomputed pre = store.get(job, waitForWrite).pre;
    const auto t1 = std::chrono::steady_clock::now();
    auto image = std::make_shared<const Image>(r.render(job, pre));
    const auto t2 = std::chrono::steady_clock::now();
    const double preS = std::chrono::duration<double>(t1 - t0).count() - (waitS - waited);
    ms += 1000.0 * (preS + std::chrono::duration<double>(t2 - t1).count());
    limits::checkFinite(*image, t->name);
    std::vector<std::function<void()>> files;
    for (const std::string& file : filesOf(*t))
      files.push_back([image, exr = fs::path(file).extension() == ".exr", staged = set.stage(file),
                       exposure = c.output.exposure, tonemap = c.output.tonemap] {
        if (exr) writeExr(*image, staged);
        else writePng(*image, staged, exposure, tonemap);
      });
    waitForWrite();
    writing.start(std::move(files));
    if (progress) {
      progress->spend("precomputes", preS);
      progress->spend("frames", std::chrono::duration<double>(t2 - t1).count());
      progress->step(t->name);
    }
  }
  waitForWrite();
  if (progress) {
    progress->spend("waiting for writes", waitS);
    progress->finish();
  }
  std::vector<std::string> written = set.commit();
  if (single) written = {out};
  std::printf("rendered %zu technique(s) at %dx%d with %s in %.0f ms\n", ts.size(), c.output.width,
              c.output.height, r.description().c_str(), ms);
  for (const std::string& w : written) std::printf("wrote %s\n", w.c_str());
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Subcommands& subs) {
  auto rf = std::make_shared<SceneFlags>();
  auto out = std::make_shared<std::string>("out");
  auto* render = app.add_subcommand("render", "render a config offscreen, write PNG (display) and EXR (linear)");
  rf->add(render);
  render->add_option("-o,--output", *out, "a folder (one file per technique and format) or a .png/.exr file")
      ->capture_default_str();
  auto cache = std::make_shared<PrecomputeCacheFlags>();
  cache->add(render);
  subs.push_back({render, [rf, out, cache] { return cmdRender(*rf, *out, *cache); }});
}

}  // namespace shadelab::cli
