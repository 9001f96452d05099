#include "cli/bench.h"

#include <CLI/CLI.hpp>

#include <memory>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <cmath>
#include <sstream>

#include "config/config.h"
#include "core/backends.h"
#include "core/diff.h"
#include "core/error.h"
#include "technique/registry.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "render/job.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/results.h"
#include "report/sweep.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr const char* kErrorDefinition =
    "over the object's pixels (pixels), against the technique's reference at quality reference_quality (CPU): "
    "rel_rmse = sqrt(sum |a-b|^2 / sum |b|^2); r = |a-b| / max(|b|, 1e-4 RMS |b|) per pixel, max_rel and p99_rel "
    "its max and 99th percentile; max_abs_over_peak = max |a-b| / max |b|; display_rmse, display_max = RMS and max "
    "difference in 8-bit sRGB code values after the display's exposure and tone map; frame_rel_rmse = rel_rmse over "
    "every pixel; twin_verdict = the GL frame against the CPU twin by the technique's tolerance (PASS, WARN, FAIL); ref_* = the same figures of the reference against itself at check_quality on the ref_pixels object "
    "pixels of every check_stride-th pixel of every check_stride-th row (its own error); "
    "*_near_reference: the figure is under well_above times the reference's own";


// The row's keys, in the order of bench.csv's columns.
json rowJson(const report::Measurement& m) {
  return {{"technique", m.technique}, {"family", m.family}, {"env", fs::path(m.env).stem().string()},
          {"param", m.param}, {"value", m.value}, {"precompute_ms", m.precomputeMs},
          {"frame_ms_osmesa", m.frameMsOsmesa}, {"frame_ms_egl", m.frameMsEgl}, {"cpu_ms", m.cpuMs},
          {"bytes", m.bytes}, {"pixels", m.pixels}, {"rel_rmse", m.relRmse}, {"max_rel", m.maxRel}, {"p99_rel", m.p99Rel},
          {"max_abs_over_peak", m.maxAbsOverPeak}, {"display_rmse", m.displayRmse}, {"display_max", m.displayMax},
          {"frame_rel_rmse", m.frameRelRmse}, {"twin_verdict", m.twinVerdict}, {"reference_quality", m.referenceQuality}, {"ref_pixels", m.refPixels},
          {"ref_rel_rmse", m.refRelRmse}, {"ref_p99_rel", m.refP99Rel}, {"ref_display_rmse", m.refDisplayRmse},
          {"rel_near_reference", m.relNearReference}, {"display_near_reference", m.displayNearReference},
          {"reference_ms", m.referenceMs}, {"reference_cached", m.referenceCached}, {"exact", m.exact}};
}

// A row as written by rowJson (advise's own picks); files go through report::parseBenchResults.
report::Measurement rowFrom(const json& j) {
  report::Measurement m;
  m.technique = j.at("technique");
  m.family = j.at("family");
  m.env = j.at("env");
  m.param = j.at("param");
  m.value = j.at("value");
  m.precomputeMs = j.at("precompute_ms");
  m.frameMsOsmesa = j.at("frame_ms_osmesa");
  m.frameMsEgl = j.at("frame_ms_egl");
  m.cpuMs = j.at("cpu_ms");
  m.bytes = j.at("bytes");
  m.pixels = j.at("pixels");
  m.relRmse = j.at("rel_rmse");
  m.maxRel = j.at("max_rel");
  m.p99Rel = j.at("p99_rel");
  m.maxAbsOverPeak = j.at("max_abs_over_peak");
  m.displayRmse = j.at("display_rmse");
  m.displayMax = j.at("display_max");
  m.frameRelRmse = j.at("frame_rel_rmse");
  m.twinVerdict = j.at("twin_verdict");
  m.referenceQuality = j.at("reference_quality");
  m.refPixels = j.at("ref_pixels");
  m.refRelRmse = j.at("ref_rel_rmse");
  m.refP99Rel = j.at("ref_p99_rel");
  m.refDisplayRmse = j.at("ref_display_rmse");
  m.relNearReference = j.at("rel_near_reference");
  m.displayNearReference = j.at("display_near_reference");
  m.referenceMs = j.at("reference_ms");
  m.referenceCached = j.at("reference_cached");
  m.exact = j.at("exact");
  return m;
}

std::string csvCell(const json& v) {
  if (v.is_string()) return "\"" + v.get<std::string>() + "\"";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  return v.dump();
}

// "[#####.....] 12/40 sh-irradiance  ETA 1m05s" on a terminal; nothing otherwise.
struct Progress {
  bool tty = isatty(2);
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  void operator()(size_t done, size_t total, const std::string& what) {
    if (!tty) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int eta = int(done ? s / done * (total - done) : 0);
    const int fill = int(30.0 * done / std::max<size_t>(total, 1));
    std::fprintf(stderr, "\r[%s%s] %zu/%zu %-24.24s ETA %dm%02ds", std::string(fill, '#').c_str(),
                 std::string(30 - fill, '.').c_str(), done, total, what.c_str(), eta / 60, eta % 60);
    if (done == total) std::fprintf(stderr, "\n");
  }
};

struct BenchFlags {
  std::string config = std::string(SHADELAB_SOURCE_DIR) + "/config/default.toml", out = "out/report";
  std::vector<std::string> envs, techniques, backends{"osmesa", "egl"};
  std::string size = "192x108", cache;
  int frames = 5;
  bool json = false, noReport = false, noCache = false;
};

// "WxH" with both in [8, 8192]; strict (sscanf's %d overflowed on 99999999999).
void parseBenchSize(const std::string& s, int& w, int& h) {
  long long W = 0, H = 0;
  char x = 0, extra = 0;
  std::istringstream is(s);
  if (!(is >> W >> x >> H) || (x != 'x' && x != 'X') || (is >> extra) || W < 8 || H < 8 || W > 8192 || H > 8192)
    throw Error("--size " + limits::echo(s) + ": expected WxH, each in [8, 8192]");
  w = int(W), h = int(H);
}

int runBench(const BenchFlags& f) {
  if (f.frames < 1 || f.frames > 1000) throw Error("--frames " + std::to_string(f.frames) + " is out of range [1, 1000]");
  if (f.out.empty()) throw Error("-o was given an empty value");
  for (const std::string& e : f.envs)
    if (e.empty()) throw Error("--env was given an empty value");
  for (const std::string& t : f.techniques)
    if (t.empty()) throw Error("--techniques was given an empty value");
  if (f.backends.empty()) throw Error("--backends needs at least one GL backend");
  const LabConfig c = loadConfig(f.config, {}, registryCatalog());
  report::SweepOptions o;
  o.envs = f.envs.empty() ? std::vector<std::string>{c.environment.file} : f.envs;
  o.techniques = f.techniques;
  o.backends = f.backends;
  o.frames = f.frames;
  parseBenchSize(f.size, o.width, o.height);
  const fs::path out(f.out);
  // Converged references are kept between runs (report/reference_cache.h).
  o.cacheDir = f.noCache ? "" : (f.cache.empty() ? (out / "reference-cache").string() : f.cache);
  // The whole report is one transaction: written into a staging folder, moved into `out` at the
  // end; an interrupted or failed run leaves `out` as it was (the reference cache is kept apart).
  OutputSet set(f.out);
  const fs::path stage = set.stagingFolder();
  Progress progress;
  json images = json::array();
  const auto rows = report::runSweep(c, o, std::ref(progress), [&](const report::Measurement& m, const report::CaseImages& im) {
    const std::string stem = m.technique + "-" + fs::path(m.env).stem().string();
    writePng(im.render, set.stage("img/" + stem + ".png"), c.output.exposure, c.output.tonemap);
    writePng(im.reference, set.stage("img/" + stem + "-reference.png"), c.output.exposure, c.output.tonemap);
    writePngDisplay(errorHeatmap(im.render, im.reference, -5.0f, 0.0f, &im.mask), set.stage("img/" + stem + "-error.png"));
    images.push_back({{"technique", m.technique}, {"env", fs::path(m.env).stem().string()}, {"render", "img/" + stem + ".png"},
                      {"reference", "img/" + stem + "-reference.png"}, {"error", "img/" + stem + "-error.png"}});
  });
  report::BenchDoc doc("sweep", "what each technique and setting costs against how far it is from its reference");
  doc.settings() = {{"config", f.config}, {"envs", o.envs}, {"techniques", f.techniques}, {"backends", o.backends},
                    {"size", f.size}, {"frames", o.frames}};
  doc.set("display", {{"exposure_ev", c.output.exposure}, {"tonemap", toneMapName(c.output.tonemap)}});
  doc.set("reference_quality", kReferenceQuality);
  doc.set("check_quality", kCheckQuality);
  doc.set("check_stride", kCheckStride);
  doc.set("well_above", report::kWellAbove);
  doc.set("error_definition", kErrorDefinition);
  doc.set("heatmap_scale", "log10 relative error, -5 (left) .. 0 (right), Turbo; grey: not the object");
  for (const auto& m : rows) doc.add("sweep", rowJson(m));
  json tech = json::object();
  for (const Technique& t : techniques())
  {
    json ps = json::object();  // the config's values: what the defaults case measured
    for (const ParamSpec& p : t.params) ps[p.name] = formatValue(p, c.params.at(t.name).all().at(p.name));
    json q = nullptr;  // the chart it is on (technique.h: Question); null: listed, not charted
    if (t.question.id) q = {{"id", t.question.id}, {"title", t.question.title}, {"measure", t.question.measure}};
    tech[t.name] = {{"family", t.family}, {"question", q}, {"summary", t.summary}, {"formula", t.formula},
                    {"tolerance_reason", t.tolerance.reason}, {"has_reference", t.reference != nullptr}, {"params", ps}};
  }
  doc.set("techniques", tech);
  doc.set("images", images);
  const json written = doc.toJson();  // refuses a non-finite figure: nothing written
  std::ofstream(set.stage("bench.json")) << written.dump(2) << "\n";
  std::ofstream csv(set.stage("bench.csv"));
  const json header = rowJson(report::Measurement{});
  bool first = true;
  for (const auto& [k, v] : header.items()) csv << (first ? "" : ",") << k, first = false;
  csv << "\n";
  for (const report::Measurement& m : rows) {
    const json r = rowJson(m);
    first = true;
    for (const auto& [k, v] : r.items()) csv << (first ? "" : ",") << csvCell(v), first = false;
    csv << "\n";
  }
  csv.close();
  if (!csv) throw Error((out / "bench.csv").string() + ": cannot write");
  if (!f.noReport) {
    // Charts and the HTML page: Debian's matplotlib through Debian's python (not the first on PATH).
    const std::string cmd = "/usr/bin/python3 '" + std::string(SHADELAB_SOURCE_DIR) + "/bench/report.py' '" + stage.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw Error(out.string() + ": building the charts and report failed (" + cmd + ")");
  }
  set.commit();
  if (f.json) std::cout << written["rows"].dump(2) << "\n";
  else
    std::printf("measured %zu cases; wrote %s, %s%s\n", rows.size(), (out / "bench.json").c_str(), (out / "bench.csv").c_str(),
                f.noReport ? "" : (", " + (out / "index.html").string() + " and the charts").c_str());
  return 0;
}

// ------------------------------------------------------------------------------ advise
struct AdviseFlags {
  std::string env, results, kind, config = std::string(SHADELAB_SOURCE_DIR) + "/config/default.toml";
  std::string metric = "rel_rmse", cache;
  double maxError = -1;
  bool json = false;
};

bool kindMatches(const std::string& kind, const std::string& family) {
  if (kind.empty()) return true;
  if (kind == "reflection") return family == "reflection";
  if (kind == "irradiance") return family == "irradiance";
  if (kind == "glossy") return family == "glossy";
  if (kind == "lights") return family == "lighting";
  throw Error("--kind " + kind + ": expected irradiance, reflection, glossy or lights");
}

// The reference's own error in the advisor's measure (the bound the choice's figure carries).
double refErrorOf(const report::Measurement& m, const std::string& metric) {
  return metric == "display_rmse" ? m.refDisplayRmse : m.refRelRmse;
}

int runAdvise(const AdviseFlags& f) {
  report::errorOf(report::Measurement{}, f.metric);  // a known measure
  if (!(f.maxError > 0) || !std::isfinite(f.maxError))
    throw Error("--max-error must be a finite number above 0 (a relative RMSE, e.g. 0.01 for 1%, or code values with --metric display_rmse)");
  if (f.env.empty()) throw Error("--env was given an empty value");
  std::vector<report::Measurement> rows;
  const std::string envStem = fs::path(f.env).stem().string();
  if (!f.results.empty()) {
    rows = report::readBenchResults(f.results, envStem);
  } else {
    report::SweepOptions o;
    o.envs = {f.env};
    o.backends = {"osmesa"};
    o.cacheDir = f.cache;
    const LabConfig c = loadConfig(f.config, {}, registryCatalog());
    for (const Technique& t : techniques())
      if (kindMatches(f.kind, t.family)) o.techniques.push_back(t.name);
    Progress progress;
    rows = report::runSweep(c, o, std::ref(progress), nullptr);
  }
  // Within budget: the figure plus the reference's own error (the true error is at most their sum).
  auto err = [&](const report::Measurement& m) { return report::errorOf(m, f.metric); };
  std::vector<report::Measurement> ok, all;
  for (const auto& m : rows)
    if (kindMatches(f.kind, m.family) && !m.exact) all.push_back(m);
  for (const auto& m : all)
    if (err(m) + refErrorOf(m, f.metric) <= f.maxError) ok.push_back(m);
  json doc = {{"env", envStem}, {"max_error", f.maxError}, {"kind", f.kind.empty() ? "any" : f.kind}, {"metric", f.metric},
              {"error", f.metric + " over the object's pixels against the reference, plus the reference's own error"}};
  auto pick = [&](bool byMemory) {
    std::vector<report::Measurement> s = ok;
    std::sort(s.begin(), s.end(), [&](const auto& a, const auto& b) {
      const double ca = byMemory ? double(a.bytes) : report::totalMs(a), cb = byMemory ? double(b.bytes) : report::totalMs(b);
      return ca != cb ? ca < cb : err(a) < err(b);
    });
    json picks = json::array();
    for (size_t i = 0; i < std::min<size_t>(2, s.size()); ++i) {
      json r = rowJson(s[i]);
      r["rank"] = i == 0 ? "choice" : "runner-up";
      picks.push_back(r);
    }
    return picks;
  };
  doc["by_time"] = pick(false);
  doc["by_memory"] = pick(true);
  if (f.json) {
    std::cout << doc.dump(2) << "\n";
  } else if (ok.empty()) {
    std::printf("nothing measured on %s is within %s %g; the most accurate was:\n", envStem.c_str(), f.metric.c_str(), f.maxError);
    auto best = std::min_element(all.begin(), all.end(), [&](auto& a, auto& b) { return err(a) < err(b); });
    if (best != all.end())
      std::printf("  %s %s=%s: %s %.4g (reference's own %.2g)\n", best->technique.c_str(), best->param.c_str(),
                  best->value.c_str(), f.metric.c_str(), err(*best), refErrorOf(*best, f.metric));
  } else {
    for (const char* by : {"by_time", "by_memory"}) {
      std::printf("%s (%s):\n", by, envStem.c_str());
      for (const json& r : doc[by]) {
        const report::Measurement m = rowFrom(r);
        std::printf("  %-10s %-22s %s%s%s  %s %.4g (reference's own %.2g)  total %.2f ms  precompute %.1f ms  %zu bytes\n",
                    r["rank"].get<std::string>().c_str(), m.technique.c_str(), m.param.c_str(), m.param.empty() ? "defaults" : "=",
                    m.value.c_str(), f.metric.c_str(), err(m), refErrorOf(m, f.metric), report::totalMs(m), m.precomputeMs, m.bytes);
      }
    }
  }
  return ok.empty() ? 1 : 0;
}


// `shadelab bench <name>`: the benchmarks of report/benchmarks.h, each a CLI11 subcommand of
// `bench` with its options' defaults as the registry or the benchmark states them.
void addBenchmarks(CLI::App& bench, Subcommands& out) {
  const char* jsonHelp = "also write the figures to this JSON file (the schema of report/bench_doc.h)";
  const CLI::Validator nonEmpty([](std::string& v) { return v.empty() ? std::string("was given an empty value") : std::string(); }, "FILE");
  auto fr = std::make_shared<report::FrameBenchOptions>();
  auto* frame = bench.add_subcommand("frame", "each technique's GL frame against a trivial shader and the background, and its CPU twin");
  frame->add_option("--width", fr->width)->capture_default_str()->check(CLI::Range(8, 8192));
  frame->add_option("--height", fr->height)->capture_default_str()->check(CLI::Range(8, 8192));
  frame->add_option("--frames", fr->frames, "GL frames timed per technique (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  frame->add_option("--cpu-frames", fr->cpuFrames, "CPU-twin frames timed per technique")->capture_default_str()->check(CLI::Range(1, 1000));
  frame->add_option("--warmup", fr->warmup, "GL frames drawn before timing")->capture_default_str()->check(CLI::Range(0, 1000));
  frame->add_option("--backends", fr->backends, "GL backends")->delimiter(',')->capture_default_str();
  frame->add_option("--env,-e", fr->env, "environment")->capture_default_str();
  frame->add_option("--json", fr->json, jsonHelp)->check(nonEmpty);
  out.push_back({frame, [fr] { return report::runFrameBench(*fr); }});

  auto li = std::make_shared<report::LightsBenchOptions>();
  auto* lights = bench.add_subcommand("lights", "the rig-lit techniques against their exact reference at each sweep value; frame times");
  lights->add_option("--width", li->width)->capture_default_str()->check(CLI::Range(8, 8192));
  lights->add_option("--height", li->height)->capture_default_str()->check(CLI::Range(8, 8192));
  lights->add_option("--frames", li->frames, "GL frames timed per technique (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  lights->add_option("--cpu-frames", li->cpuFrames, "CPU-twin frames timed per technique")->capture_default_str()->check(CLI::Range(1, 1000));
  lights->add_option("--backend", li->backend, backendNames(Backends::Gl, " | "))->capture_default_str();
  lights->add_option("--objects", li->objects, "sphere, plane, torus")->delimiter(',')->capture_default_str();
  lights->add_option("--json", li->json, jsonHelp)->check(nonEmpty);
  out.push_back({lights, [li] { return report::runLightsBench(*li); }});

  auto ir = std::make_shared<report::IrradianceBenchOptions>();
  auto* irr = bench.add_subcommand("irradiance", "irradiance techniques against brute force at each sweep value; SH projection and map generation times");
  irr->add_option("--normals", ir->normals, "normals (Fibonacci sphere) for the error figures")->capture_default_str()->check(CLI::Range(1, 1000000));
  irr->add_option("--runs", ir->runs, "timed runs per fast measurement (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  irr->add_option("--threads", ir->threads, "OpenMP threads for the timings (1: steadiest on a shared machine)")->capture_default_str()->check(CLI::Range(1, 1024));
  irr->add_option("--envs", ir->envs, "media/world/<name>.exr")->delimiter(',')->capture_default_str();
  irr->add_option("--techniques,-t", ir->techniques, "irradiance techniques (default: all)")->delimiter(',');
  irr->add_option("--grid", ir->grids, "TECHNIQUE:A,B: cross the registry sweeps of A and B")->capture_default_str();
  irr->add_flag("!--no-generation", ir->generation, "skip the brute-force generation table (minutes)");
  irr->add_option("--json", ir->json, jsonHelp)->check(nonEmpty);
  out.push_back({irr, [ir] { return report::runIrradianceBench(*ir); }});

  auto sh = std::make_shared<report::ShBenchOptions>();
  auto* shb = bench.add_subcommand("sh", "SH projection time against order: direct float/double and FFT sums, against streaming the texels");
  shb->add_option("--runs", sh->runs, "runs per figure (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  shb->add_option("--orders", sh->orders, "SH orders to time")->delimiter(',')->capture_default_str();
  shb->add_option("--threads", sh->threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 1024));
  shb->add_flag("--cpu-time", sh->cpuTime, "time by process CPU time instead of wall time");
  shb->add_option("--env,-e", sh->env, "the map (and it upsampled to 4096 wide)")->capture_default_str();
  shb->add_option("--json", sh->json, jsonHelp)->check(nonEmpty);
  out.push_back({shb, [sh] { return report::runShBench(*sh); }});

  auto gl = std::make_shared<report::GlossyBenchOptions>();
  auto* glossy = bench.add_subcommand("glossy", "the glossy prefilter's fast path: time, and error against brute force per level");
  glossy->add_option("--size", gl->size, "face side of level 0")->capture_default_str()->check(CLI::Range(4, 2048));
  glossy->add_option("--levels", gl->levels, "levels of the chain")->capture_default_str()->check(CLI::Range(1, 12));
  glossy->add_option("--samples", gl->samples, "texels per level checked against brute force")->capture_default_str()->check(CLI::Range(4, 100000));
  glossy->add_option("--runs", gl->runs, "timed runs (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  glossy->add_option("--ggx-samples", gl->ggxSamples, "FIS samples per texel of the GGX chain")->capture_default_str()->check(CLI::Range(1, 65536));
  glossy->add_option("--max-error", gl->maxError, "the budget the level table marks its choice for")->capture_default_str()->check(CLI::PositiveNumber);
  glossy->add_option("--env,-e", gl->env, "environment")->capture_default_str();
  glossy->add_option("--json", gl->json, jsonHelp)->check(nonEmpty);
  out.push_back({glossy, [gl] { return report::runGlossyBench(*gl); }});

  auto ss = std::make_shared<report::SplitSumBenchOptions>();
  auto* split = bench.add_subcommand("split-sum", "the GGX split sum's error against the full integral, stage by stage, over roughness x n.v");
  split->add_option("--envs", ss->envs, "media/world/<name>.exr")->delimiter(',')->capture_default_str();
  split->add_option("--roughness", ss->roughness, "perceptual roughness values")->delimiter(',')->capture_default_str();
  split->add_option("--nv", ss->nv, "n.v values")->delimiter(',')->capture_default_str();
  split->add_option("--directions", ss->directions, "directions per cell")->capture_default_str()->check(CLI::Range(2, 100000));
  split->add_option("--size", ss->size, "face side of the chains' level 0")->capture_default_str()->check(CLI::Range(4, 2048));
  split->add_option("--levels", ss->levels, "levels of the chains")->capture_default_str()->check(CLI::Range(2, 12));
  split->add_option("--samples", ss->samples, "FIS samples per texel")->capture_default_str()->check(CLI::Range(1, 65536));
  split->add_option("--json", ss->json, jsonHelp)->check(nonEmpty);
  out.push_back({split, [ss] { return report::runSplitSumBench(*ss); }});

  auto st = std::make_shared<report::StartupBenchOptions>();
  auto* startup = bench.add_subcommand("startup", "each command's start-up and peak memory against a program that does nothing");
  startup->add_option("--runs", st->runs, "fresh processes per command (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  startup->add_option("--before", st->before, "another shadelab binary to time in the same run (e.g. main's)");
  startup->add_option("--env,-e", st->env, "environment for eval/render and the decode figure")->capture_default_str();
  startup->add_flag("!--no-memory", st->memory, "skip the glossy commands' peak-memory table");
  startup->add_option("--json", st->json, jsonHelp)->check(nonEmpty);
  out.push_back({startup, [st] { return report::runStartupBench(*st); }});
}

}  // namespace

void addBenchCommands(CLI::App& app, Subcommands& out) {
  auto b = std::make_shared<BenchFlags>();
  auto* bench = app.add_subcommand("bench", "speed against accuracy: every technique x sweep x environment; CSV, JSON, charts, HTML report");
  bench->add_option("--config,-c", b->config, "config for the scene and parameters")->capture_default_str();
  bench->add_option("--env,-e", b->envs, "environments (default: the config's); repeatable");
  bench->add_option("--techniques,-t", b->techniques, "technique names (default: all)");
  bench->add_option("--backends", b->backends, "GL backends to time")->delimiter(',')->capture_default_str();
  bench->add_option("--size", b->size, "frame size WxH for timing and error")->capture_default_str();
  bench->add_option("--frames", b->frames, "timed frames per case (median)")->capture_default_str();
  bench->add_option("--out,-o", b->out, "output folder")->capture_default_str();
  bench->add_flag("--no-report", b->noReport, "CSV and JSON only, no charts or HTML");
  bench->add_flag("--json", b->json, "print the rows as JSON");
  bench->add_option("--cache", b->cache, "folder for references kept between runs (default: OUT/reference-cache)");
  bench->add_flag("--no-cache", b->noCache, "render every reference again, keep none");
  auto a = std::make_shared<AdviseFlags>();
  auto* advise = app.add_subcommand("advise", "the cheapest technique and parameters whose measured error is within a budget");
  advise->add_option("--env,-e", a->env, "environment")->required();
  advise->add_option("--max-error", a->maxError, "error budget in the --metric's units, e.g. 0.01")->required();
  advise->add_option("--metric", a->metric, "rel_rmse (linear) | display_rmse (8-bit sRGB code values)")->capture_default_str();
  advise->add_option("--cache", a->cache, "folder for references kept between runs when measuring now");
  advise->add_option("--kind", a->kind, "irradiance | reflection | glossy | lights");
  advise->add_option("--results", a->results, "a bench.json to choose from (default: measure now)");
  advise->add_option("--config,-c", a->config, "config for the scene when measuring")->capture_default_str();
  advise->add_flag("--json", a->json, "print JSON");
  addBenchmarks(*bench, out);  // `bench <name>`: before `bench` itself, which runs when none is named
  bench->require_subcommand(0, 1);
  out.push_back({bench, [b] { return runBench(*b); }});
  out.push_back({advise, [a] { return runAdvise(*a); }});
}

}  // namespace shadelab::cli
