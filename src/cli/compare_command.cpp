#include "cli/compare_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/cache_flags.h"
#include "cli/domain_json.h"
#include "cli/scene_flags.h"
#include "core/diff.h"
#include "core/error.h"
#include "core/exit_codes.h"
#include "core/image_codec.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "render/frame.h"
#include "render/job.h"
#include "report/precompute_store.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the order written

namespace {

// A level given by a flag: finite and >= 0 (a NaN level passed every comparison).
void checkLevel(const CLI::Option* opt, double v) {
  if (opt && opt->count() > 0) limits::number(opt->get_name(), v, 0, 1e30);
}

struct CompareFlags {
  std::string a = "osmesa", b = "cpu", out;
  std::string image, imageSpace = "linear";  // --image: another renderer's frame in place of --a
  const CLI::Option* against = nullptr;
  double failRmse = -1, warnRmse = -1, failOutliers = -1, failP99 = -1;
  int referenceQuality = kReferenceQuality;
  bool json = false, wholeFrame = false, frames = false;
  std::vector<const CLI::Option*> levels;
  PrecomputeCacheFlags cache;
};

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Another renderer's frame (compare --image), refused with one line naming what is wrong before
// anything is measured or written: its size, integer samples taken as linear, a non-finite
// pixel, an alpha that disagrees with the object's mask (alpha >= 0.5 on the object, < 0.5 off it).
Image readFrame(const std::string& path, const std::string& space, const LabConfig& c, const PixelMask& mask) {
  const std::unique_ptr<codec::Decoder> d = codec::openDecoder(path);
  const codec::Header& h = d->header();
  if (h.depth > 1) throw Error(path + ": a volume image, not a frame");
  if (h.width != c.output.width || h.height != c.output.height)
    throw Error(path + ": " + sizeText(h.width, h.height) + ", but the config's frame is " + sizeText(c.output.width, c.output.height) +
                " (render it at that size, or give -s " + sizeText(h.width, h.height) + ")");
  if (space == "linear" && !h.floatSamples)
    throw Error(path + ": integer samples (an 8- or 16-bit image) are not linear radiance: write a float EXR, or give "
                "--image-space srgb to decode it by its colour chunks");
  if (space == "srgb" && h.floatSamples) throw Error(path + ": float samples are linear as stored: --image-space srgb is for integer images");
  Image img(h.width, h.height);
  d->readRgb(reinterpret_cast<float*>(img.pixels.data()));
  size_t bad = 0, first = 0;
  for (size_t i = 0; i < img.pixels.size(); ++i)
    if (!std::isfinite(img.pixels[i].x + img.pixels[i].y + img.pixels[i].z) && bad++ == 0) first = i;
  if (bad > 0)
    throw Error(path + ": " + std::to_string(bad) + " pixel(s) are NaN or infinite, the first at (" + std::to_string(first % size_t(h.width)) +
                ", " + std::to_string(first / size_t(h.width)) + ")");
  if (h.alpha) {
    std::vector<float> a(img.pixels.size());
    d->readAlpha(a.data());
    size_t off = 0;
    first = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (!(a[i] >= 0.5f) != !mask.on[i] && off++ == 0) first = i;
    if (off > 0)
      throw Error(path + ": its alpha disagrees with the object's mask at " + std::to_string(off) + " of " + std::to_string(a.size()) +
                  " pixels, the first at (" + std::to_string(first % size_t(h.width)) + ", " + std::to_string(first / size_t(h.width)) +
                  ") (expected alpha >= 0.5 where the pixel's centre ray hits the object, < 0.5 elsewhere)");
  }
  return img;
}

int cmdCompare(const SceneFlags& f, CompareFlags cf) {
  checkLevel(cf.levels[0], cf.failRmse);
  checkLevel(cf.levels[1], cf.warnRmse);
  checkLevel(cf.levels[2], cf.failOutliers);
  checkLevel(cf.levels[3], cf.failP99);
  const LabConfig c = f.load();
  const auto ts = selected(c);
  const bool fromImage = !cf.image.empty();
  if (fromImage) {
    if (ts.size() != 1) throw Error("--image takes one technique (--technique NAME): the frame is one technique's");
    if (cf.against->count() == 0) cf.b = "reference";  // an image is measured against the exact answer unless told
    cf.a = "image";
  }
  if (cf.imageSpace != "linear" && cf.imageSpace != "srgb") throw Error("--image-space " + cf.imageSpace + ": expected linear or srgb");
  std::unique_ptr<OutputSet> heatmaps;
  auto heatmapName = [&](const Technique& t) { return t.name + "-" + objectKindName(c.object) + "-" + cf.a + "-vs-" + cf.b + "-error.png"; };
  if (!cf.out.empty()) {
    heatmaps = std::make_unique<OutputSet>(cf.out);
    for (const Technique* t : ts) heatmaps->checkTarget(heatmapName(*t));
  } else if (cf.frames) {
    throw Error("--frames writes into -o's folder: give -o DIR");
  }
  // --frames: the two frames measured beside the heatmap, linear EXR and display PNG.
  auto frameName = [&](const Technique& t, const std::string& side, const char* ext) {
    return t.name + "-" + objectKindName(c.object) + "-" + side + ext;
  };
  if (cf.frames)
    for (const Technique* t : ts)
      for (const std::string& side : {cf.a, cf.b})
        for (const char* ext : {".exr", ".png"}) heatmaps->checkTarget(frameName(*t, side, ext));
  const Environment env = loadEnvironment(c.environment);
  std::optional<Renderer> raOwn;
  if (!fromImage) raOwn.emplace(cf.a);
  Renderer rb(cf.b);
  const std::string da = fromImage ? cf.image + " (" + cf.imageSpace + ")" : raOwn->description();
  const std::string& db = rb.description();
  int worst = 0;
  json results = json::array();
  report::PrecomputeStore store(cf.cache.folder());  // the folder bench reads too
  // One technique at a time: its two frames are dropped before the next.
  for (size_t i = 0; i < ts.size(); ++i) {
    const Precomputed pre = store.get(jobFor(c, *ts[i], env)).pre;
    const RenderJob job = jobFor(c, *ts[i], env, cf.referenceQuality);
    const PixelMask objectMask = surfaceMask(jobFor(c, *ts[i], env));
    const Image ia = fromImage ? readFrame(cf.image, cf.imageSpace, c, objectMask) : raOwn->render(job, pre);
    const Image ib = rb.render(job, pre);
    const Tolerance& tol = ts[i]->toleranceFor(c.params.at(ts[i]->name));  // a branch may name its own
    FailLevels lv{cf.failRmse >= 0 ? cf.failRmse : tol.relRmse, 0, cf.failOutliers >= 0 ? cf.failOutliers : tol.outlierFraction,
                  cf.failP99 >= 0 ? cf.failP99 : tol.p99Rel};
    lv.warnRelRmse = cf.warnRmse >= 0 ? cf.warnRmse : 0.5 * lv.relRmse;
    // Over the object's pixels (the background is the environment, not the technique).
    const PixelMask& mask = objectMask;
    const PixelMask* m = cf.wholeFrame ? nullptr : &mask;
    const DiffStats d = diffImages(ia, ib, DiffOptions{m, displayOf(c)});
    const Verdict v = lv.judge(d);
    const std::vector<DomainCount> outside = domainCounts(job, mask);
    worst = std::max(worst, int(v.code));
    const char* verdictName = v.name();
    std::string heatmap;
    if (!cf.out.empty()) {
      const std::string name = heatmapName(*ts[i]);
      heatmap = (fs::path(cf.out) / name).string();
      writePngDisplay(errorHeatmap(ia, ib, -5.0f, 0.0f, m), heatmaps->stage(name));
      if (cf.frames)
        for (const auto& [side, im] : {std::pair<const std::string&, const Image&>{cf.a, ia}, {cf.b, ib}}) {
          writeExr(im, heatmaps->stage(frameName(*ts[i], side, ".exr")));
          writePng(im, heatmaps->stage(frameName(*ts[i], side, ".png")), c.output.exposure, c.output.tonemap);
        }
    }
    json r = {{"technique", ts[i]->name}, {"a", cf.a}, {"b", cf.b}, {"a_device", da}, {"b_device", db},
              {"width", c.output.width}, {"height", c.output.height}, {"over", cf.wholeFrame ? "frame" : "surface"},
              {"pixels", d.pixels}, {"rmse", d.rmse}, {"rel_rmse", d.relRmse}, {"max_abs", d.maxAbs},
              {"max_pixel", {d.maxX, d.maxY}}, {"max_abs_over_peak", d.maxAbsOverPeak}, {"max_rel", d.maxRel},
              {"p99_rel", d.p99Rel}, {"outlier_fraction", d.outlierFraction}, {"non_finite", d.nonFinite},
              {"display_rmse", d.displayRmse}, {"display_max", d.displayMax},
              {"fail_rel_rmse", lv.relRmse}, {"warn_rel_rmse", lv.warnRelRmse}, {"fail_outlier_fraction", lv.outlierFraction},
              {"fail_p99_rel", lv.p99Rel}, {"tolerance_reason", tol.reason}, {"verdict", verdictName},
              {"verdict_reasons", v.reasons}};
    r["outside_domain"] = json::array();
    for (const DomainCount& o : outside) {
      json x = domainJson(*o.domainCase, o.light, job.lights);
      x["pixels"] = o.pixels;
      r["outside_domain"].push_back(x);
    }
    if (cf.b == "reference" || cf.a == "reference") r["reference_quality"] = cf.referenceQuality;
    if (!heatmap.empty()) r["heatmap"] = heatmap, r["heatmap_scale"] = "log10 relative error, -5 (left) .. 0 (right), Turbo";
    results.push_back(r);
    if (!cf.json) {
      std::printf("%s %s: %s vs %s over %zu %s pixels  rel RMSE %.3g (fail > %.3g)  p99 rel %.3g (fail > %.3g)  max rel %.3g  "
                  "max %.3g at (%d, %d) = %.3g of the peak  display RMSE %.3g, max %.3g code values  outliers %.3g%% (fail > %.3g%%)\n",
                  verdictName, ts[i]->name.c_str(), cf.a.c_str(), cf.b.c_str(), d.pixels, cf.wholeFrame ? "frame" : "surface",
                  d.relRmse, lv.relRmse, d.p99Rel, lv.p99Rel, d.maxRel, d.maxAbs, d.maxX, d.maxY, d.maxAbsOverPeak,
                  d.displayRmse, d.displayMax, 100 * d.outlierFraction, 100 * lv.outlierFraction);
      if (v.code != Verdict::Pass) std::printf("  %s: %s\n", verdictName, v.why().c_str());
      for (const DomainCount& o : outside)
        std::printf("  outside its domain at %zu of %zu surface pixels (light %d, %s): %s: %s\n", o.pixels, mask.count(), o.light,
                    lightKindName(job.lights[size_t(o.light)].kind), o.domainCase->id, o.domainCase->reason);
      if (!heatmap.empty()) std::printf("  heatmap %s (log10 relative error -5 .. 0, scale bar at the bottom)\n", heatmap.c_str());
    }
  }
  if (heatmaps) heatmaps->commit();
  if (cf.json) std::cout << (results.size() == 1 ? results[0] : results).dump(2) << "\n";
  static_assert(Verdict::Pass == exitcode::kOk.code && Verdict::Warn == exitcode::kCompareWarn.code &&
                Verdict::Fail == exitcode::kCompareFail.code, "compare's verdicts are its exit codes");
  return worst;
}

}  // namespace

void addCompareCommand(CLI::App& app, Subcommands& subs) {
  auto cmpf = std::make_shared<SceneFlags>();
  auto f = std::make_shared<CompareFlags>();
  CompareFlags& cf = *f;
  auto* compare = app.add_subcommand("compare", "render on two backends and diff them; exit 0 pass, 1 warn, 2 fail, 3 error");
  cmpf->add(compare, false);
  compare->add_option("--a", cf.a, "first backend")->capture_default_str();
  compare->add_option("--b,--against", cf.b, "second backend, taken as the reference: a backend, or 'reference' "
                      "for the technique's exact integration")->capture_default_str();
  cf.against = compare->get_option("--b");
  compare->add_option("--image", cf.image, "measure this frame of another renderer (a linear float EXR of the config's size; "
                      "`shadelab scene --json` says how to render it) in place of --a, against --against (default: reference)");
  compare->add_option("--image-space", cf.imageSpace, "how --image's samples are read: linear (float samples as stored) | "
                      "srgb (an integer image decoded by its colour chunks)")->capture_default_str();
  compare->add_option("-o,--output", cf.out, "folder for the false-colour error heatmaps");
  cf.levels.push_back(compare->add_option("--fail-rel-rmse", cf.failRmse, "fail above this relative RMSE (default: the technique's tolerance)"));
  cf.levels.push_back(compare->add_option("--warn-rel-rmse", cf.warnRmse, "warn above this relative RMSE (default: half the fail level)"));
  cf.levels.push_back(compare->add_option("--fail-outliers", cf.failOutliers, "fail above this share of pixels over 2% error (default: the technique's)"));
  cf.levels.push_back(compare->add_option("--fail-p99-rel", cf.failP99, "fail above this 99th percentile of the per-pixel relative error (default: the technique's)"));
  compare->add_option("--reference-quality", cf.referenceQuality, "sample multiplier of 'reference' (bench measures against the same)")
      ->capture_default_str()->check(CLI::Range(1, 64));
  compare->add_flag("--whole-frame", cf.wholeFrame, "measure every pixel, background included (default: the object's pixels)");
  compare->add_flag("--json", cf.json, "print the figures as JSON");
  compare->add_flag("--frames", cf.frames, "with -o: also write the two frames measured (linear EXR and display PNG)");
  cf.cache.add(compare);
  subs.push_back({compare, [cmpf, f] { return cmdCompare(*cmpf, *f); }, exitcode::kCompareError.code});
}

}  // namespace shadelab::cli
