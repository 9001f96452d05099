#include "cli/cli.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <omp.h>

#include <chrono>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/bench.h"
#include "cli/ltc.h"
#include "cli/maps.h"
#include "cli/prefilter.h"
#include "config/config.h"
#include "core/diff.h"
#include "cli/sh.h"
#include "cli/view.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "scene/band_limit.h"
#include "technique/registry.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the order written

namespace {


std::string defaultConfigPath() { return std::string(SHADELAB_SOURCE_DIR) + "/config/default.toml"; }

// Flags shared by render, compare and eval: a config and the keys a flag may override.
struct SceneFlags {
  std::string config = defaultConfigPath();
  std::string technique, env, backend, size, object;
  std::vector<std::string> sets;
  std::vector<std::pair<const char*, CLI::Option*>> given;  // flags whose value must not be empty

  void add(CLI::App* app, bool withBackend = true) {
    given.emplace_back("--config", app->add_option("--config,-c", config, "TOML config (default: the lab's config/default.toml)"));
    given.emplace_back("--technique", app->add_option("--technique,-t", technique, "technique name, or 'all' (see `shadelab list`)"));
    given.emplace_back("--env", app->add_option("--env,-e", env, "environment map (equirectangular, 2:1), overrides environment.file"));
    if (withBackend) given.emplace_back("--backend", app->add_option("--backend,-b", backend, backendNames(Backends::Config, " | ")));
    given.emplace_back("--size", app->add_option("--size,-s", size, "output size WxH, e.g. 1280x720"));
    given.emplace_back("--object", app->add_option("--object", object, "sphere | plane | torus"));
    app->add_option("--set", sets, "override any config key: --set camera.fov_y=60 (TOML value syntax)");
  }

  LabConfig load() const {
    // A flag given with an empty value is an error, not "use the config's" (-t '' rendered the default).
    for (const auto& [name, opt] : given)
      for (const std::string& r : opt->results())
        if (r.find_first_not_of(" \t") == std::string::npos) throw Error(std::string(name) + " was given an empty value");
    std::vector<std::string> o = flagOverrides({technique, env, backend, object, size});
    o.insert(o.end(), sets.begin(), sets.end());
    return loadConfig(config, o, registryCatalog());
  }
};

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

// Each technique's precompute, run once however many backends render it.
std::vector<Precomputed> precomputeAll(const LabConfig& c, const std::vector<const Technique*>& ts, const Environment& env) {
  std::vector<Precomputed> pres;
  for (const Technique* t : ts) pres.push_back(precomputeFor(jobFor(c, *t, env)));
  return pres;
}

// Renders with one backend, reusing one GL context for every technique.
std::vector<Image> renderAll(const LabConfig& c, const std::vector<const Technique*>& ts, const Environment& env,
                             const std::vector<Precomputed>& pres, const std::string& backend, std::string& description,
                             int referenceQuality = 1) {
  std::vector<Image> images;
  std::unique_ptr<GlRenderer> gl;
  if (isGlBackend(backend)) {
    gl = std::make_unique<GlRenderer>(backend);
    description = gl->description();
  } else if (backend == "cpu") {
    description = "cpu: C++ twin, " + std::to_string(omp_get_max_threads()) + " OpenMP threads";
  } else if (backend == "reference") {
    description = "reference: exact integration on the CPU";
  } else {
    throw Error("unknown backend '" + backend + "' (known: " + backendNames(Backends::All) + ")");
  }
  for (size_t i = 0; i < ts.size(); ++i) {
    const RenderJob job = jobFor(c, *ts[i], env, referenceQuality);
    // An exact technique is its own reference.
    const bool ref = backend == "reference" && ts[i]->reference;
    images.push_back(gl ? gl->render(job, pres[i]) : renderCpu(job, pres[i], ref));
  }
  return images;
}

json vec3Json(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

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
  const Environment env = loadEnvironment(c.environment);
  std::string description;
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Image> images = renderAll(c, ts, env, precomputeAll(c, ts, env), c.backend, description);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Everything rendered: only now are files written, all or none (OutputSet).
  for (size_t i = 0; i < ts.size(); ++i) limits::checkFinite(images[i], ts[i]->name);
  OutputSet set(single ? o.parent_path().string() : out);
  for (size_t i = 0; i < ts.size(); ++i) {
    std::vector<std::string> files;
    if (single) files.push_back(o.filename().string());
    else
      for (const std::string& fmt : c.output.formats) files.push_back(ts[i]->name + "-" + objectKindName(c.object) + "." + fmt);
    for (const std::string& file : files) {
      const std::string staged = set.stage(file);
      if (fs::path(file).extension() == ".exr") writeExr(images[i], staged);
      else writePng(images[i], staged, c.output.exposure, c.output.tonemap);
    }
  }
  std::vector<std::string> written = set.commit();
  if (single) written = {out};
  std::printf("rendered %zu technique(s) at %dx%d with %s in %.0f ms\n", ts.size(), c.output.width,
              c.output.height, description.c_str(), ms);
  for (const std::string& w : written) std::printf("wrote %s\n", w.c_str());
  return 0;
}

// ------------------------------------------------------------------------------ compare
struct CompareFlags {
  std::string a = "osmesa", b = "cpu", out;
  double failRmse = -1, warnRmse = -1, failOutliers = -1, failP99 = -1;
  int referenceQuality = kReferenceQuality;
  bool json = false, wholeFrame = false;
  std::vector<const CLI::Option*> levels;
};

int cmdCompare(const SceneFlags& f, const CompareFlags& cf) {
  checkLevel(cf.levels[0], cf.failRmse);
  checkLevel(cf.levels[1], cf.warnRmse);
  checkLevel(cf.levels[2], cf.failOutliers);
  checkLevel(cf.levels[3], cf.failP99);
  const LabConfig c = f.load();
  const auto ts = selected(c);
  const Environment env = loadEnvironment(c.environment);
  std::string da, db;
  const std::vector<Precomputed> pres = precomputeAll(c, ts, env);
  const std::vector<Image> ia = renderAll(c, ts, env, pres, cf.a, da, cf.referenceQuality);
  const std::vector<Image> ib = renderAll(c, ts, env, pres, cf.b, db, cf.referenceQuality);
  int worst = 0;
  json results = json::array();
  std::unique_ptr<OutputSet> heatmaps;
  if (!cf.out.empty()) heatmaps = std::make_unique<OutputSet>(cf.out);
  for (size_t i = 0; i < ts.size(); ++i) {
    const Tolerance& tol = ts[i]->toleranceFor(c.params.at(ts[i]->name));  // a branch may name its own
    FailLevels lv{cf.failRmse >= 0 ? cf.failRmse : tol.relRmse, 0, cf.failOutliers >= 0 ? cf.failOutliers : tol.outlierFraction,
                  cf.failP99 >= 0 ? cf.failP99 : tol.p99Rel};
    lv.warnRelRmse = cf.warnRmse >= 0 ? cf.warnRmse : 0.5 * lv.relRmse;
    // Over the object's pixels (the background is the environment, not the technique).
    const PixelMask mask = surfaceMask(jobFor(c, *ts[i], env));
    const PixelMask* m = cf.wholeFrame ? nullptr : &mask;
    const DiffStats d = diffImages(ia[i], ib[i], DiffOptions{m, displayOf(c)});
    const Verdict v = lv.judge(d);
    worst = std::max(worst, int(v.code));
    const char* verdictName = v.name();
    std::string heatmap;
    if (!cf.out.empty()) {
      const std::string name = ts[i]->name + "-" + objectKindName(c.object) + "-" + cf.a + "-vs-" + cf.b + "-error.png";
      heatmap = (fs::path(cf.out) / name).string();
      writePngDisplay(errorHeatmap(ia[i], ib[i], -5.0f, 0.0f, m), heatmaps->stage(name));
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
      if (!heatmap.empty()) std::printf("  heatmap %s (log10 relative error -5 .. 0, scale bar at the bottom)\n", heatmap.c_str());
    }
  }
  if (heatmaps) heatmaps->commit();
  if (cf.json) std::cout << (results.size() == 1 ? results[0] : results).dump(2) << "\n";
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
    results.push_back({{"technique", t.name}, {"quantity", t.value ? "value" : quantityName(t.quantity)}, {"normal", vec3Json(n)},
                       {"view", vec3Json(s.view)}, {"value", vec3Json(value)}});
  }
  if (asJson) {
    std::cout << (dirsFile.empty() && results.size() == 1 ? results[0] : results).dump(2) << "\n";
  } else {
    for (const json& r : results)
      std::printf("%s %s n=(%g, %g, %g) v=(%g, %g, %g): %g %g %g\n", t.name.c_str(), r["quantity"].get<std::string>().c_str(),
                  double(r["normal"][0]), double(r["normal"][1]), double(r["normal"][2]), double(r["view"][0]),
                  double(r["view"][1]), double(r["view"][2]), double(r["value"][0]), double(r["value"][1]),
                  double(r["value"][2]));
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
  return 0;
}

}  // namespace

int run(int argc, char** argv) {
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
  compare->add_option("-o,--output", cf.out, "folder for the false-colour error heatmaps");
  cf.levels.push_back(compare->add_option("--fail-rel-rmse", cf.failRmse, "fail above this relative RMSE (default: the technique's tolerance)"));
  cf.levels.push_back(compare->add_option("--warn-rel-rmse", cf.warnRmse, "warn above this relative RMSE (default: half the fail level)"));
  cf.levels.push_back(compare->add_option("--fail-outliers", cf.failOutliers, "fail above this share of pixels over 2% error (default: the technique's)"));
  cf.levels.push_back(compare->add_option("--fail-p99-rel", cf.failP99, "fail above this 99th percentile of the per-pixel relative error (default: the technique's)"));
  compare->add_option("--reference-quality", cf.referenceQuality, "sample multiplier of 'reference' (bench measures against the same)")
      ->capture_default_str()->check(CLI::Range(1, 64));
  compare->add_flag("--whole-frame", cf.wholeFrame, "measure every pixel, background included (default: the object's pixels)");
  compare->add_flag("--json", cf.json, "print the figures as JSON");
  subs.push_back({compare, [&] { return cmdCompare(cmpf, cf); }});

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

  bool listJson = false, listLights = false, listGlsl = false;
  auto* list = app.add_subcommand("list", "list the technique registry (--lights: the light kinds)");
  list->add_flag("--json", listJson, "print JSON");
  list->add_flag("--lights", listLights, "the light kinds a config's [[lights]] take, with their parameters");
  list->add_flag("--glsl", listGlsl, "with --lights: the GLSL generated from them (scene/light_kinds.glsl)")->needs("--lights");
  subs.push_back({list, [&] { return listLights ? cmdListLights(listJson, listGlsl) : cmdList(listJson); }});
  addShCommand(app, subs);

  addMapCommands(app, subs);
  addBenchCommands(app, subs);
  addPrefilterCommand(app, subs);
  addLtcCommand(app, subs);
  addViewCommand(app, subs);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other error (CLI11's own print adds a second).
    std::fprintf(stderr, "error: %s (see --help)\n", limits::oneLine(e.what()).c_str());
    return e.get_exit_code();
  }
  try {
    for (const Subcommand& s : subs)
      if (*s.app) return s.run();
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(e.what()).c_str());
    return *compare ? 3 : 1;
  } catch (const InternalError& e) {
    std::fprintf(stderr, "error: %s (a bug in shadelab: please report it)\n", limits::oneLine(e.what()).c_str());
    return 70;  // EX_SOFTWARE
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "error: out of memory (inputs are bounded by the limits in README \"Limits\"; please report this)\n");
    return *compare ? 3 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", limits::oneLine(e.what()).c_str());
    return *compare ? 3 : 1;
  }
  return 0;
}

}  // namespace shadelab::cli
