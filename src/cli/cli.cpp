#include "cli/cli.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <omp.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>
#include <optional>
#include <regex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/bench.h"
#include "cli/export_blender.h"
#include "cli/scene.h"
#include "cli/scene_flags.h"
#include "cli/ltc.h"
#include "cli/maps.h"
#include "cli/prefilter.h"
#include "config/config.h"
#include "config/config_keys.h"
#include "core/diff.h"
#include "cli/sh.h"
#include "cli/view.h"
#include "core/error.h"
#include "core/exit_codes.h"
#include "core/image_codec.h"
#include "core/limits.h"
#include "core/fatal_signals.h"
#include "core/output_set.h"
#include "core/progress.h"
#include "core/process.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "report/precompute_store.h"
#include "scene/band_limit.h"
#include "sh/sh.h"
#include "technique/registry.h"
#include "core/paths.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the order written

namespace {


std::vector<const Technique*> selected(const LabConfig& c) {
  std::vector<const Technique*> out;
  if (c.technique == "all")
    for (const Technique& t : techniques()) out.push_back(&t);
  else
    out.push_back(&findTechnique(c.technique));
  return out;
}

// The one config -> job path (render/job.h), with the reference's quality for this command.
RenderJob jobFor(const LabConfig& c, const Technique& t, const Environment& env, int referenceQuality = 1) {
  RenderJob j = jobFromConfig(c, t, env);
  j.referenceQuality = referenceQuality;
  return j;
}

json vec3Json(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

// A technique outside its domain (technique.h: DomainCase) at light `light` of the scene's, as
// eval and compare report it: "returns" is "limit" (the defined limit) or "method" (its own value).
json domainJson(const DomainCase& c, int light, const std::vector<Light>& lights) {
  return {{"case", c.id}, {"light", light}, {"kind", lightKindName(lights[size_t(light)].kind)},
          {"returns", c.limit ? "limit" : "method"}, {"reason", c.reason}};
}

glm::vec3 parseVec3(const std::string& s, const std::string& flag) {
  return limits::direction(flag + " " + limits::echo(s), limits::parseVec3(s, flag));
}

// A level given by a flag: finite and >= 0 (a NaN level passed every comparison).
void checkLevel(const CLI::Option* opt, double v) {
  if (opt && opt->count() > 0) limits::number(opt->get_name(), v, 0, 1e30);
}

// ------------------------------------------------------------------------------ render
int cmdRender(const SceneFlags& f, const std::string& out) {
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
  // One technique at a time, its image written and dropped before the next (memory: one frame,
  // whatever -t all holds).
  // -t all takes a while: a progress line (core/progress.h) and where the time went.
  std::optional<ProgressLine> progress;
  if (ts.size() > 1) progress.emplace("render", ts.size());
  report::PrecomputeStore store(report::precomputeCacheDir("", ""));  // $SHADELAB_PRECOMPUTE_CACHE, when set
  for (const Technique* t : ts) {
    const auto t0 = std::chrono::steady_clock::now();
    const RenderJob job = jobFor(c, *t, env);
    const Precomputed pre = store.get(job).pre;
    const auto t1 = std::chrono::steady_clock::now();
    const Image image = r.render(job, pre);
    const auto t2 = std::chrono::steady_clock::now();
    ms += std::chrono::duration<double, std::milli>(t2 - t0).count();
    limits::checkFinite(image, t->name);
    for (const std::string& file : filesOf(*t)) {
      const std::string staged = set.stage(file);
      if (fs::path(file).extension() == ".exr") writeExr(image, staged);
      else writePng(image, staged, c.output.exposure, c.output.tonemap);
    }
    if (progress) {
      progress->spend("precomputes", std::chrono::duration<double>(t1 - t0).count());
      progress->spend("frames", std::chrono::duration<double>(t2 - t1).count());
      progress->spend("writes", std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count());
      progress->step(t->name);
    }
  }
  if (progress) progress->finish();
  std::vector<std::string> written = set.commit();
  if (single) written = {out};
  std::printf("rendered %zu technique(s) at %dx%d with %s in %.0f ms\n", ts.size(), c.output.width,
              c.output.height, r.description().c_str(), ms);
  for (const std::string& w : written) std::printf("wrote %s\n", w.c_str());
  return 0;
}

// ------------------------------------------------------------------------------ compare
struct CompareFlags {
  std::string a = "osmesa", b = "cpu", out;
  std::string image, imageSpace = "linear";  // --image: another renderer's frame in place of --a
  const CLI::Option* against = nullptr;
  double failRmse = -1, warnRmse = -1, failOutliers = -1, failP99 = -1;
  int referenceQuality = kReferenceQuality;
  bool json = false, wholeFrame = false, frames = false;
  std::vector<const CLI::Option*> levels;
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
  report::PrecomputeStore store(report::precomputeCacheDir("", ""));  // $SHADELAB_PRECOMPUTE_CACHE, when set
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

// ------------------------------------------------------------------------------ eval
int cmdEval(const SceneFlags& f, const std::string& normal, const std::string& view, const std::string& dirsFile,
            bool asJson) {
  const LabConfig c = f.load();
  if (c.technique == "all") throw Error("eval takes one technique (--technique NAME)");
  const Technique& t = findTechnique(c.technique);
  std::vector<glm::vec3> normals;
  if (!normal.empty()) normals.push_back(parseVec3(normal, "--normal"));
  if (!dirsFile.empty()) {
    const std::vector<glm::vec3> d = limits::readDirsFile(dirsFile);
    if (d.empty()) throw Error(dirsFile + ": no directions in it (one 'x y z' a line)");
    normals.insert(normals.end(), d.begin(), d.end());
  }
  if (normals.empty()) throw Error("eval needs --normal x,y,z or --dirs FILE");
  const std::optional<glm::vec3> v = view.empty() ? std::nullopt : std::optional(parseVec3(view, "--view"));
  // The file is opened only when the technique reads it (an analytic one starts in milliseconds).
  const Environment env = t.environment.needed(c.params.at(t.name)) ? loadEnvironment(c.environment) : placeholderEnvironment(t.name);
  RenderJob job = jobFor(c, t, env);
  const Precomputed pre = precomputeFor(job);
  // A visualisation (sh-basis) reports its signed value, not the colour it shows.
  const CpuShader shade = (t.value ? t.value : t.cpu)(ShadeInputs{job.params, pre, env, shadedLights(job)});
  json results = json::array();
  for (const glm::vec3& n : normals) {
    Surface s{};
    s.position = glm::vec3(0.0f);
    s.normal = n;
    s.view = v.value_or(n);  // default: seen head-on
    const glm::vec3 value = shade(s);
    limits::checkFinite(std::vector<glm::dvec3>{glm::dvec3(value)}, t.name + " at n = " + vec3Json(n).dump());
    json outside = json::array();
    for (const DomainHit& h : domainHits(t, job.params, job.lights, s)) outside.push_back(domainJson(*h.domainCase, h.light, job.lights));
    results.push_back({{"technique", t.name}, {"quantity", t.value ? "value" : quantityName(t.quantity)}, {"normal", vec3Json(n)},
                       {"view", vec3Json(s.view)}, {"value", vec3Json(value)}, {"outside_domain", outside}});
  }
  if (asJson) {
    std::cout << (dirsFile.empty() && results.size() == 1 ? results[0] : results).dump(2) << "\n";
  } else {
    for (const json& r : results) {
      std::printf("%s %s n=(%g, %g, %g) v=(%g, %g, %g): %g %g %g\n", t.name.c_str(), r["quantity"].get<std::string>().c_str(),
                  double(r["normal"][0]), double(r["normal"][1]), double(r["normal"][2]), double(r["view"][0]),
                  double(r["view"][1]), double(r["view"][2]), double(r["value"][0]), double(r["value"][1]),
                  double(r["value"][2]));
      for (const json& o : r["outside_domain"])
        std::printf("  outside its domain (light %d, %s): %s: %s\n", o["light"].get<int>(), o["kind"].get<std::string>().c_str(),
                    o["case"].get<std::string>().c_str(), o["reason"].get<std::string>().c_str());
    }
  }
  return 0;
}

// ------------------------------------------------------------------------------ list
const char* lightParamTypeName(LightParam::Type t) {
  switch (t) {
    case LightParam::Type::Point: return "point";
    case LightParam::Type::Vector: return "vector";
    case LightParam::Type::Direction: return "direction";
    case LightParam::Type::Length: return "length";
    case LightParam::Type::Flag: return "flag";
    case LightParam::Type::Points: return "points";
  }
  return "?";
}

std::string lightParamRange(const LightParam& p) {
  char b[96];
  switch (p.type) {
    case LightParam::Type::Point: return "|x|, |y|, |z| <= 1e4 m";
    case LightParam::Type::Vector: std::snprintf(b, sizeof b, "length %g to %g m", p.min, p.max); return b;
    case LightParam::Type::Direction: return "non-zero, normalised";
    case LightParam::Type::Length: std::snprintf(b, sizeof b, "%g to %g m", p.min, p.max); return b;
    case LightParam::Type::Flag: return "true | false (optional)";
    case LightParam::Type::Points: std::snprintf(b, sizeof b, "%g to %g points", p.min, p.max); return b;
  }
  return "";
}

// The light kinds (scene/light_kinds.h) as the config takes them, or the GLSL generated from them.
int cmdListLights(bool asJson, bool glsl) {
  if (glsl) {
    std::cout << lightKindsGlsl();
    return 0;
  }
  if (asJson) {
    json all = json::array();
    for (const LightKindSpec* k : lightKinds()) {
      json ps = json::array();
      for (const LightParam& p : k->params)
        ps.push_back({{"name", p.name}, {"type", lightParamTypeName(p.type)}, {"range", lightParamRange(p)},
                      {"unit", p.unit()}, {"required", p.required}, {"help", p.help}});
      all.push_back({{"kind", k->name}, {"summary", k->summary},
                     {"strength", {{"key", k->strength.key}, {"unit", k->strength.unit}, {"meaning", k->strength.meaning}}},
                     {"parameters", ps}, {"glsl", std::string("glsl/") + k->glsl}, {"drawn", k->intersect != nullptr},
                     {"exact_irradiance", k->exactIrradiance != nullptr}});
    }
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  for (const LightKindSpec* k : lightKinds()) {
    std::printf("%-12s %s\n", k->name, k->summary);
    for (const LightParam& p : k->params)
      std::printf("  %-12s %-9s %-26s %s\n", p.name, lightParamTypeName(p.type), lightParamRange(p).c_str(), p.help);
    std::printf("  %-12s %-9s %-26s colour x strength (%s)\n", "color", "rgb", "[0, 1] per channel", k->strength.key);
    std::printf("  %-12s %-9s %-26s %s\n", k->strength.key, "number", (std::string("0 to 1e6 ") + k->strength.unit).c_str(),
                k->strength.meaning);
    std::printf("  %-12s glsl/%s%s%s\n", "twins", k->glsl, k->intersect ? ", drawn" : "",
                k->exactIrradiance ? ", exact irradiance" : "");
  }
  return 0;
}

// A Markdown cell: pipes escaped, one line.
std::string cell(std::string s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

// docs/techniques.md, generated from the registry and the light kinds (tests/CMakeLists.txt's
// `docs-techniques` fails when the file differs from this output).
int cmdListMarkdown() {
  std::printf("# Techniques and light kinds\n\n"
              "Generated by `shadelab list --markdown` from the technique registry (src/technique/registry.cpp)\n"
              "and the light kinds (src/scene/lights/<kind>.cpp); do not edit: the test `docs-techniques` fails\n"
              "when this file differs. `shadelab list` prints the same at a terminal, `--json` for scripts.\n");
  std::vector<std::string> families;
  for (const Technique& t : techniques())
    if (std::find(families.begin(), families.end(), t.family) == families.end()) families.push_back(t.family);
  for (const std::string& f : families) {
    std::printf("\n## %s\n\n| technique | computes | formula |\n| --- | --- | --- |\n", f.c_str());
    for (const Technique& t : techniques())
      if (t.family == f) std::printf("| [`%s`](#%s) | %s | `%s` |\n", t.name.c_str(), t.name.c_str(), cell(t.summary).c_str(), cell(t.formula).c_str());
    for (const Technique& t : techniques()) {
      if (t.family != f) continue;
      std::printf("\n### %s\n\n%s\n\n", t.name.c_str(), cell(t.summary).c_str());
      std::printf("- shader `glsl/%s`; %s%s\n", t.glsl.c_str(), quantityName(t.quantity), t.precompute ? ", with a precompute step" : "");
      std::printf("- reference: %s; tolerance rel RMSE %g, outliers %g, p99 %g (%s)\n",
                  t.reference ? "its own converged reference (`compare --against reference`)" : "none (the twin is exact)",
                  t.tolerance.relRmse, t.tolerance.outlierFraction, t.tolerance.p99Rel, cell(t.tolerance.reason).c_str());
      if (t.question.title) std::printf("- charted under: %s\n", cell(t.question.title).c_str());
      if (t.params.empty()) continue;
      std::printf("\n| parameter | type | default | range | meaning |\n| --- | --- | --- | --- | --- |\n");
      for (const ParamSpec& p : t.params)
        std::printf("| `%s` | %s | `%s` | %s | %s |\n", p.name.c_str(), paramTypeName(p.type), cell(formatValue(p, p.def)).c_str(),
                    cell(p.rangeText()).c_str(), cell(p.help).c_str());
    }
  }
  std::printf("\n## Light kinds\n\nEach `[[lights]]` table takes `kind` and that kind's keys, `color = [r, g, b]` in [0, 1]\n"
              "and its strength key (0 to 1e6), which scales the colour.\n");
  for (const LightKindSpec* k : lightKinds()) {
    std::printf("\n### %s\n\n%s. GLSL `glsl/%s`%s%s.\n\n| key | type | range | meaning |\n| --- | --- | --- | --- |\n", k->name,
                cell(k->summary).c_str(), k->glsl, k->intersect ? ", drawn" : "", k->exactIrradiance ? ", exact irradiance" : "");
    for (const LightParam& p : k->params)
      std::printf("| `%s` | %s | %s | %s |\n", p.name, lightParamTypeName(p.type), cell(lightParamRange(p)).c_str(), cell(p.help).c_str());
    std::printf("| `%s` | number | 0 to 1e6 %s | %s |\n", k->strength.key, k->strength.unit, cell(k->strength.meaning).c_str());
  }
  return 0;
}

// The stated limits (core/limits.h: statedLimits): docs/limits.md with --markdown (the test
// `docs-techniques` fails when the file differs from this output).
int cmdListLimits(bool asJson, bool markdown) {
  const std::vector<limits::StatedLimit> rows = limits::statedLimits();
  if (asJson) {
    json all = json::array();
    for (const limits::StatedLimit& r : rows) all.push_back({{"input", r.input}, {"limit", r.limit}});
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  if (!markdown) {
    for (const limits::StatedLimit& r : rows) std::printf("%s\n  %s\n", r.input.c_str(), r.limit.c_str());
    return 0;
  }
  std::printf("# Limits\n\n"
              "Generated by `shadelab list --limits --markdown` from src/core/limits.h; do not edit: the test\n"
              "`docs-techniques` fails when this file differs.\n\n"
              "Every input has a stated limit, checked before anything is allocated; going over it is one\n"
              "error line naming the file, key or flag. Within them, no command needs more than %s\n"
              "(`shadelab bench memory` measures the largest cases).\n\n"
              "| input | limit |\n| --- | --- |\n",
              limits::bytesText(std::uintmax_t(limits::kMemoryBudgetMiB) << 20).c_str());
  for (const limits::StatedLimit& r : rows) std::printf("| %s | %s |\n", r.input.c_str(), r.limit.c_str());
  return 0;
}

// The config's own keys (config/config_keys.h): docs/config-keys.md with --markdown (the test
// `docs-techniques` fails when the file differs from this output).
int cmdListConfigKeys(bool asJson, bool markdown) {
  const std::vector<ConfigKey>& rows = configKeys();
  auto ui = [](const ConfigKey& k) {
    if (!k.hasUiRange()) return std::string();
    std::ostringstream os;
    os << "[" << k.uiMin << ", " << k.uiMax << "]";
    return os.str();
  };
  if (asJson) {
    json all = json::array();
    for (const ConfigKey& k : rows) {
      json r = {{"key", k.key}, {"type", configKeyTypeName(k.type)}, {"default", k.def}, {"unit", k.unit}, {"summary", k.summary}};
      if (k.hasRange()) r["min"] = k.min, r["max"] = k.max;
      if (k.hasUiRange()) r["ui_min"] = k.uiMin, r["ui_max"] = k.uiMax;
      all.push_back(r);
    }
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  if (!markdown) {
    for (const ConfigKey& k : rows)
      std::printf("%-28s %-8s %-14s %s%s\n", k.key.c_str(), configKeyTypeName(k.type), k.def.c_str(),
                  k.rangeText().empty() ? "" : (k.rangeText() + "  ").c_str(), k.summary.c_str());
    return 0;
  }
  std::printf("# Config keys\n\n"
              "Generated by `shadelab list --config-keys --markdown` from src/config/config_keys.cpp; do not edit:\n"
              "the test `docs-techniques` fails when this file differs. The config checker and the app's panel\n"
              "read the same table. A value outside its range is an error naming the file, line and key; the\n"
              "panel's slider covers the \"slider\" span where one is given (the config still takes the whole range).\n\n"
              "| key | type | default | range | slider | meaning |\n| --- | --- | --- | --- | --- | --- |\n");
  for (const ConfigKey& k : rows)
    std::printf("| `%s` | %s | %s | %s | %s | %s |\n", k.key.c_str(), configKeyTypeName(k.type),
                k.def.empty() ? "" : ("`" + k.def + "`").c_str(), k.rangeText().c_str(), ui(k).c_str(), k.summary.c_str());
  return 0;
}

// The exit codes (core/exit_codes.h); --markdown: the table of docs/usage.md's "Errors and exit codes".
int cmdListExitCodes(bool asJson, bool markdown) {
  const auto codeText = [](const exitcode::ExitCode& c) {
    return c.code == exitcode::kSignal.code ? std::string("128 + N") : std::to_string(c.code);
  };
  if (asJson) {
    json all = json::array();
    for (const exitcode::ExitCode& c : exitcode::kAll)
      all.push_back({{"code", codeText(c)}, {"commands", c.commands}, {"meaning", c.meaning}});
    std::cout << all.dump(2) << "\n";
    return exitcode::kOk.code;
  }
  if (markdown) std::printf("| exit code | commands | meaning |\n| --- | --- | --- |\n");
  for (const exitcode::ExitCode& c : exitcode::kAll)
    std::printf(markdown ? "| %s | %s | %s |\n" : "%-8s %-26s %s\n", codeText(c).c_str(), c.commands, c.meaning);
  return exitcode::kOk.code;
}

int cmdList(bool asJson) {
  if (asJson) {
    json all = json::array();
    for (const Technique& t : techniques()) {
      json ps = json::array();
      for (const ParamSpec& p : t.params) {
        json jp = {{"name", p.name}, {"type", paramTypeName(p.type)}, {"default", formatValue(p, p.def)},
                   {"range", p.rangeText()}, {"unit", p.unit}, {"help", p.help}};
        if (p.type == ParamType::Float || p.type == ParamType::Int || p.type == ParamType::Color)
          jp["min"] = p.min, jp["max"] = p.max;
        ps.push_back(jp);
      }
      all.push_back({{"name", t.name}, {"family", t.family}, {"summary", t.summary}, {"formula", t.formula},
                     {"quantity", quantityName(t.quantity)}, {"glsl", "glsl/" + t.glsl},
                     {"precompute", t.precompute != nullptr}, {"parameters", ps},
                     {"tolerance", {{"rel_rmse", t.tolerance.relRmse}, {"outlier_fraction", t.tolerance.outlierFraction},
                                    {"p99_rel", t.tolerance.p99Rel},
                                    {"reason", t.tolerance.reason}}}});
    }
    std::cout << all.dump(2) << "\n";
    return 0;
  }
  for (const Technique& t : techniques()) {
    std::printf("%-22s %-11s %s\n", t.name.c_str(), t.family.c_str(), t.summary.c_str());
    std::printf("  %-20s %s\n", "formula", t.formula);
    std::printf("  %-20s %s%s, glsl/%s\n", "computes", quantityName(t.quantity),
                t.precompute ? ", with a precompute step" : "", t.glsl.c_str());
    for (const ParamSpec& p : t.params)
      std::printf("  %-20s %-9s = %-18s %s; %s\n", p.name.c_str(), paramTypeName(p.type), formatValue(p, p.def).c_str(),
                  p.rangeText().c_str(), p.help.c_str());
  }
  // Settings every technique sees, with what they cost in accuracy.
  std::printf("\nenvironment settings (the config's [environment], every technique)\n");
  std::printf("  %-20s %s\n", "rotation", "degrees about rotation_axis (right-handed); SH techniques turn their coefficients by rotation matrices");
  std::printf("  %-20s %s\n", "rotation_axis", "[x, y, z], default [0, 1, 0]");
  std::printf("  %-20s int 0..%d: the environment replaced by its SH reconstruction (scene/band_limit.h), rebuilt on a\n"
              "  %-20s lat-long grid of 16 rows a band (at least 128) and read bilinearly: that grid alone is up to %.0e\n"
              "  %-20s relative RMSE off the exact band-limited radiance (tests/test_band_limit.cpp, city, studio, sunrise,\n"
              "  %-20s orders 2..64; the figure for the map in use is printed when it loads)\n",
              "sh_order", sh::kMaxProjectOrder, "", kBandLimitGridErrorBound, "", "");
  std::printf("  %-20s %s\n", "sh_window", "none | hann | lanczos, with sh_order");
  return 0;
}

// An error about a file being written names the file the user asked for: the staging folder
// (core/output_set.h) and a writer's temporary (".NAME.partial.PID.N.EXT") are taken out.
std::string userPaths(std::string m) {
  static const std::regex staging(R"(\.shadelab-staging-[0-9]+-[0-9a-f]+/)");
  static const std::regex partial(R"((^|[/ "'(])\.([^/ "']+)\.partial\.[0-9]+(\.[0-9]+)?)");
  m = std::regex_replace(m, staging, "");
  return std::regex_replace(m, partial, "$1$2");
}

}  // namespace

// A flag given an empty value is an error in every subcommand (`--cache ''`, `--lesson ''`):
// never the default, never 0.
void refuseEmptyValues(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_size_max() == 0) continue;  // not given, or a flag without a value
    for (const std::string& r : o->results())
      if (r.find_first_not_of(" \t") == std::string::npos) throw Error(o->get_name() + " was given an empty value");
  }
  for (const CLI::App* sub : app.get_subcommands()) refuseEmptyValues(*sub);
}

// What was printed reaches stdout, or the run fails: `> /dev/full` is an error (one line, exit
// != 0); a closed pipe ends quietly, as Unix tools do (SIGPIPE, or EPIPE where it is ignored).
// A run that already printed its error line keeps it as the one line.
int finishOutput(int rc, int errorCode, bool errorPrinted = false) {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout;
  if (!failed || errorPrinted) return rc;
  const int e = errno;
  if (e == EPIPE) return rc ? rc : errorCode;
  std::fprintf(stderr, "error: stdout: cannot write what was printed (%s)\n", e ? std::strerror(e) : "a write failed");
  return rc ? rc : errorCode;
}

int run(int argc, char** argv) {
  fatal::ignoreFileSizeSignal();  // a file over `ulimit -f` is a failed write (one line), not a core dump
  CLI::App app{"shadelab: a shading lab for area, ambient and environment lighting"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");

  Subcommands subs;  // every subcommand, in the order --help lists them
  SceneFlags rf;
  std::string out = "out";
  auto* render = app.add_subcommand("render", "render a config offscreen, write PNG (display) and EXR (linear)");
  rf.add(render);
  render->add_option("-o,--output", out, "a folder (one file per technique and format) or a .png/.exr file")
      ->capture_default_str();
  subs.push_back({render, [&] { return cmdRender(rf, out); }});

  SceneFlags cmpf;
  CompareFlags cf;
  auto* compare = app.add_subcommand("compare", "render on two backends and diff them; exit 0 pass, 1 warn, 2 fail, 3 error");
  cmpf.add(compare, false);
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
  subs.push_back({compare, [&] { return cmdCompare(cmpf, cf); }, exitcode::kCompareError.code});

  SceneFlags ef;
  std::string normal, view, dirs;
  bool evalJson = false;
  auto* eval = app.add_subcommand("eval", "evaluate a technique's CPU twin for given directions");
  ef.add(eval, false);
  eval->add_option("--normal,-n", normal, "surface normal x,y,z");
  eval->add_option("--view,-v", view, "view vector x,y,z, towards the eye (default: the normal)");
  eval->add_option("--dirs", dirs, "file of normals, one 'x y z' per line");
  eval->add_flag("--json", evalJson, "print JSON");
  subs.push_back({eval, [&] { return cmdEval(ef, normal, view, dirs, evalJson); }});

  bool listJson = false, listLights = false, listGlsl = false, listMarkdown = false, listLimits = false, listExitCodes = false,
       listConfigKeys = false;
  auto* list = app.add_subcommand("list", "list the technique registry (--lights: the light kinds)");
  list->add_flag("--json", listJson, "print JSON");
  list->add_flag("--lights", listLights, "the light kinds a config's [[lights]] take, with their parameters");
  list->add_flag("--glsl", listGlsl, "with --lights: the GLSL generated from them (scene/light_kinds.glsl)")->needs("--lights");
  list->add_flag("--limits", listLimits, "every input's stated limit (--markdown: docs/limits.md is this output)")
      ->excludes("--lights");
  list->add_flag("--exit-codes", listExitCodes, "every exit code and what it means (--markdown: the table in docs/usage.md)")
      ->excludes("--lights")->excludes("--limits");
  list->add_flag("--config-keys", listConfigKeys, "the config's own keys: type, default, range (--markdown: docs/config-keys.md)")
      ->excludes("--lights")->excludes("--limits")->excludes("--exit-codes");
  list->add_flag("--markdown", listMarkdown, "techniques and light kinds as Markdown (docs/techniques.md is this output)")
      ->excludes("--json")->excludes("--lights");
  subs.push_back({list, [&] {
                    return listConfigKeys ? cmdListConfigKeys(listJson, listMarkdown)
                           : listExitCodes ? cmdListExitCodes(listJson, listMarkdown)
                           : listLimits ? cmdListLimits(listJson, listMarkdown)
                           : listMarkdown ? cmdListMarkdown()
                           : listLights   ? cmdListLights(listJson, listGlsl)
                                          : cmdList(listJson);
                  },
                  exitcode::kError.code, false});
  addShCommand(app, subs);
  addSceneCommand(app, subs);
  addExportCommand(app, subs);

  addMapCommands(app, subs);
  addBenchCommands(app, subs);
  addPrefilterCommand(app, subs);
  addLtcCommand(app, subs);
  addViewCommand(app, subs);
  // A parse error's exit code: that of the subcommand argv[1] names.
  int parseErrorCode = exitcode::kError.code;
  for (const Subcommand& s : subs)
    if (argc > 1 && s.app->get_parent() == &app && s.app->check_name(argv[1])) parseErrorCode = s.errorCode;
  try {
    // CLI11 says "A subcommand is required" for `shadelab rendr`: the word is named here.
    if (argc > 1 && argv[1][0] != '-') {
      std::string known;
      bool found = false;
      for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
        known += (known.empty() ? "" : ", ") + s->get_name();
        found = found || s->check_name(argv[1]);
      }
      if (!found) {
        std::fprintf(stderr, "error: unknown subcommand '%s' (known: %s; see --help)\n", limits::echo(argv[1]).c_str(), known.c_str());
        return exitcode::kError.code;
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return finishOutput(app.exit(e), exitcode::kError.code);
  } catch (const CLI::CallForAllHelp& e) {
    return finishOutput(app.exit(e), exitcode::kError.code);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return finishOutput(app.exit(e), exitcode::kError.code);  // --version and the like
    // One line, like every other error (CLI11's own print adds a second), and the exit code of
    // every other error: CLI11's own codes (104 for a bad number, 105 for one out of range, 109
    // for an unknown flag, ...) are not shadelab's (core/exit_codes.h).
    std::fprintf(stderr, "error: %s (see --help)\n", limits::oneLine(e.what()).c_str());
    return parseErrorCode;
  }
  const Subcommand* chosen = nullptr;
  for (const Subcommand& s : subs)
    if (*s.app) {
      chosen = &s;
      break;
    }
  const int errorCode = chosen ? chosen->errorCode : exitcode::kError.code;
  int rc = 0;
  bool errorPrinted = false;  // a failure's one error line is out
  try {
    refuseEmptyValues(app);
    if (chosen) {
      // The CPU work's threads, checked before any work: libgomp would print its own line.
      if (chosen->startsThreads) checkThreadsCanStart(omp_get_max_threads());
      rc = chosen->run();
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(userPaths(e.what())).c_str());
    rc = errorCode;
    errorPrinted = true;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "error: %s (a bug in shadelab: please report it)\n", limits::oneLine(e.what()).c_str());
    rc = exitcode::kInternal.code;
    errorPrinted = true;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (inputs are bounded by the limits in docs/limits.md; please report this)\n");
    rc = errorCode;
    errorPrinted = true;
  } catch (const std::system_error& e) {
    std::fprintf(stderr, "error: %s (%s)\n", limits::oneLine(e.what()).c_str(),
                 e.code() == std::errc::resource_unavailable_try_again ? "a thread or process could not be started" : "a system call failed");
    rc = errorCode;
    errorPrinted = true;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(e.what()).c_str());
    rc = errorCode;
    errorPrinted = true;
  }
  return finishOutput(rc, errorCode, errorPrinted);
}

}  // namespace shadelab::cli
