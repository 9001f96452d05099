#include "cli/bench.h"
#include "cli/advise.h"
#include "cli/bench_peers.h"
#include "cli/sweep_progress.h"
#include "cli/validators.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "config/config.h"
#include "core/backends.h"
#include "core/diff.h"
#include "core/error.h"
#include "core/exit_codes.h"
#include "technique/registry.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/process.h"
#include "render/job.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/measurement_row.h"
#include "report/precompute_store.h"
#include "report/results.h"
#include "report/sweep.h"
#include "core/paths.h"
#include "glossy/prefilter.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// A glossy chain's --levels, kMinChainLevels to `most`, refused with the reason
// (glossy::chainLevelsProblem) rather than a bare range; whether they fit --size is checked
// with the size, before any work.
CLI::Validator chainLevelsFlag(int most) {
  return CLI::Validator(
      [most](std::string& v) {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0') return "expected a whole number (was '" + v.substr(0, 60) + "')";
        if (n < glossy::kMinChainLevels) return glossy::chainLevelsProblem(int(n), 1 << 30);
        if (n > most) return v + " levels: at most " + std::to_string(most);
        return std::string();
      },
      "INT in [" + std::to_string(glossy::kMinChainLevels) + " - " + std::to_string(most) + "]");
}

constexpr const char* kErrorDefinition =
    "over the object's pixels (pixels), against the technique's reference at quality reference_quality (CPU): "
    "rel_rmse = sqrt(sum |a-b|^2 / sum |b|^2); r = |a-b| / max(|b|, 1e-4 RMS |b|) per pixel, max_rel and p99_rel "
    "its max and 99th percentile; max_abs_over_peak = max |a-b| / max |b|; display_rmse, display_max = RMS and max "
    "difference in 8-bit sRGB code values after the display's exposure and tone map; frame_rel_rmse = rel_rmse over "
    "every pixel; twin_verdict = the GL frame against the CPU twin by the technique's tolerance (PASS, WARN, FAIL); ref_* = the same figures of the reference against itself at check_quality on the ref_pixels object "
    "pixels of every check_stride-th pixel of every check_stride-th row (its own error); "
    "*_near_reference: the figure is under well_above times the reference's own";


// The report step's time limit: a full sweep's charts take about a minute on two cores.

// A whole text file, its write checked (a full disk is an error, not a short file).
void writeText(const std::string& file, const std::string& text, const std::string& name) {
  std::ofstream o(file, std::ios::binary);
  o << text;
  o.close();
  if (!o) throw Error(name + ": cannot write (" + std::strerror(errno) + ")");
}

// A file name's part from a case's parameter and value ("filter=ewa 8 (taps)" -> "filter-ewa-8-taps"):
// letters, digits, '.', '_' and '-' only, each run of anything else one '-'.
std::string fileSafe(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const bool keep = std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' || ch == '-';
    if (keep) out += ch;
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

// Each environment's name in the report: its file's stem, with as many of its folders as make
// it differ from the others' (a/city.exr and b/city.exr: "a-city", "b-city"). The same file
// twice is refused.
std::map<std::string, std::string> envLabels(const std::vector<std::string>& paths) {
  std::map<std::string, std::string> out;
  std::vector<fs::path> norm;
  for (const std::string& p : paths) {
    const fs::path n = fs::absolute(p).lexically_normal();
    if (std::find(norm.begin(), norm.end(), n) != norm.end()) throw Error("--env " + limits::echo(p) + " is given twice");
    norm.push_back(n);
  }
  for (size_t depth = 0;; ++depth) {
    std::map<std::string, int> count;
    std::vector<std::string> labels;
    for (const fs::path& n : norm) {
      std::string l = n.stem().string();
      fs::path d = n.parent_path();
      for (size_t k = 0; k < depth && !d.empty() && d != d.parent_path(); ++k, d = d.parent_path()) l = d.filename().string() + "-" + l;
      labels.push_back(l);
      ++count[l];
    }
    bool unique = true;
    for (const auto& [l, c] : count) unique = unique && c == 1;
    if (unique || depth > 64) {
      for (size_t i = 0; i < paths.size(); ++i) out[paths[i]] = labels[i];
      return out;
    }
  }
}

struct BenchFlags {
  std::string config = shadelab::dataDir() + "/config/default.toml", out = "out/report";
  std::vector<std::string> envs, techniques, backends{"osmesa", "egl"};
  std::string size = "192x108", cache, precomputeCache;
  int frames = 5;
  bool json = false, noReport = false, noCache = false;
};

// "WxH" with both in [8, 8192] and at most kMaxBenchPixels; strict (sscanf's %d overflowed on
// 99999999999).
void parseBenchSize(const std::string& s, int& w, int& h) {
  long long W = 0, H = 0;
  char x = 0, extra = 0;
  std::istringstream is(s);
  if (!(is >> W >> x >> H) || (x != 'x' && x != 'X') || (is >> extra) || W < limits::kMinFrameSide || H < limits::kMinFrameSide ||
      W > limits::kMaxFrameSide || H > limits::kMaxFrameSide)
    throw Error("--size " + limits::echo(s) + ": expected WxH, each in [" + std::to_string(limits::kMinFrameSide) + ", " +
                std::to_string(limits::kMaxFrameSide) + "]");
  if (W * H > limits::kMaxBenchPixels)
    throw Error("--size " + limits::echo(s) + ": over the sweep's limit of " + std::to_string(limits::kMaxBenchPixels) +
                " pixels (2048x2048; the reference, its check and the frames are held at once)");
  w = int(W), h = int(H);
}

int runBench(const BenchFlags& f) {
  if (f.frames < 1 || f.frames > limits::kMaxBenchFrames)
    throw Error("--frames " + std::to_string(f.frames) + " is out of range [1, " + std::to_string(limits::kMaxBenchFrames) + "]");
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
  // And precomputes (report/precompute_store.h), in a folder tests share through the variable.
  o.precomputeCacheDir = f.noCache ? "" : report::precomputeCacheDir(f.precomputeCache, (out / "precompute-cache").string());
  // The whole report is one transaction: written into a staging folder, moved into `out` at the
  // end; an interrupted or failed run leaves `out` as it was (the reference cache is kept apart).
  OutputSet set(f.out);
  for (const char* file : {"bench.json", "bench.csv", "index.html"}) set.checkTarget(file);
  const fs::path stage = set.stagingFolder();
  SweepProgress progress(f.json);
  o.progressLine = &progress.line;
  std::vector<std::pair<std::string, std::string>> unmeasured;
  o.unmeasured = &unmeasured;
  json images = json::array(), caseImages = json::array();  // the defaults' images; every case's
  const std::map<std::string, std::string> label = envLabels(o.envs);
  std::set<std::string> stems;
  std::string defaultsReference;  // a case whose reference is its defaults' points to that file
  auto rows = report::runSweep(c, o, std::ref(progress), [&](const report::Measurement& m, const report::CaseImages& im) {
    const std::string base = m.technique + "-" + label.at(m.env) + (m.param.empty() ? "" : "--" + fileSafe(m.param + "-" + m.value));
    std::string stem = base;
    for (int k = 2; !stems.insert(stem).second; ++k) stem = base + "-" + std::to_string(k);  // two values, one file name
    writePng(im.render, set.stage("img/" + stem + ".png"), c.output.exposure, c.output.tonemap);
    if (m.param.empty() || im.ownReference)
      writePng(im.reference, set.stage("img/" + stem + "-reference.png"), c.output.exposure, c.output.tonemap);
    if (m.param.empty()) defaultsReference = "img/" + stem + "-reference.png";
    writePngDisplay(errorHeatmap(im.render, im.reference, -5.0f, 0.0f, &im.mask), set.stage("img/" + stem + "-error.png"));
    json entry = {{"technique", m.technique}, {"env", label.at(m.env)}, {"param", m.param}, {"value", m.value},
                  {"own_reference", im.ownReference}, {"render", "img/" + stem + ".png"},
                  {"reference", m.param.empty() || im.ownReference ? "img/" + stem + "-reference.png" : defaultsReference},
                  {"error", "img/" + stem + "-error.png"}};
    caseImages.push_back(entry);
    if (m.param.empty())
      images.push_back({{"technique", m.technique}, {"env", label.at(m.env)}, {"render", entry["render"]},
                        {"reference", entry["reference"]}, {"error", entry["error"]}});
  });
  for (report::Measurement& m : rows) m.env = label.at(m.env);
  report::BenchDoc doc("sweep", "what each technique and setting costs against how far it is from its reference");
  doc.settings() = {{"config", f.config}, {"envs", o.envs}, {"techniques", f.techniques}, {"backends", o.backends},
                    {"size", f.size}, {"frames", o.frames}};
  doc.set("display", {{"exposure_ev", c.output.exposure}, {"tonemap", toneMapName(c.output.tonemap)}});
  doc.set("reference_quality", kReferenceQuality);
  doc.set("check_quality", kCheckQuality);
  doc.set("check_stride", kCheckStride);
  doc.set("well_above", report::kWellAbove);
  doc.set("error_definition", kErrorDefinition);
  json skipped = json::object();
  for (const auto& [name, why] : unmeasured) skipped[name] = why;
  doc.set("not_measured", skipped);
  doc.set("heatmap_scale", "log10 relative error, -5 (left) .. 0 (right), Turbo; grey: not the object");
  for (const auto& m : rows) doc.add("sweep", report::measurementJson(m));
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
  doc.set("case_images", caseImages);
  const json written = doc.toJson();  // refuses a non-finite figure: nothing written
  writeText(set.stage("bench.json"), written.dump(2) + "\n", (out / "bench.json").string());
  writeText(set.stage("bench.csv"), report::measurementCsv(rows), (out / "bench.csv").string());
  if (!f.noReport) {
    // Charts and the HTML page: Debian's matplotlib through Debian's python (not the first on
    // PATH), started from an argument vector: the paths are never seen by a shell.
    const std::string script = shadelab::dataDir() + "/bench/report.py";
    const ChildResult r = runChild({"/usr/bin/python3", script, stage.string()}, ChildOptions{limits::kReportTimeLimitS});
    if (!r.ok()) {
      const std::string last = r.lastErrorLine();
      throw Error(out.string() + ": the report step (bench/report.py) " + r.status() + (last.empty() ? "" : ": " + last) +
                  "; nothing was written");
    }
  }
  set.commit();
  if (f.json) {
    std::cout << written["rows"].dump(2) << "\n";
  } else {
    std::printf("measured %zu cases; wrote %s, %s%s\n", rows.size(), (out / "bench.json").c_str(), (out / "bench.csv").c_str(),
                f.noReport ? "" : (", " + (out / "index.html").string() + " and the charts").c_str());
    for (const auto& [name, why] : unmeasured)
      std::printf("not measured: %s (%s; `shadelab bench area-lights` measures the area-light techniques)\n", name.c_str(), why.c_str());
  }
  return 0;
}


// `shadelab bench <name>`: the benchmarks of report/benchmarks.h, each a CLI11 subcommand of
// `bench` with its options' defaults as the registry or the benchmark states them.
void addBenchmarks(CLI::App& bench, Subcommands& out) {
  const char* jsonHelp = "also write the figures to this JSON file (the schema of report/bench_doc.h)";
  // The JSON file is checked before the benchmark runs: a device, FIFO or link is refused now.
  const CLI::Validator nonEmpty(
      [](std::string& v) {
        if (v.empty()) return std::string("was given an empty value");
        try {
          limits::checkOutputFile(v);
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "FILE");
  auto fr = std::make_shared<report::FrameBenchOptions>();
  auto* frame = bench.add_subcommand("frame", "each technique's GL frame against a trivial shader and the background, and its CPU twin");
  frame->add_option("--width", fr->width)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
  frame->add_option("--height", fr->height)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
  frame->add_option("--frames", fr->frames, "GL frames timed per technique (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  frame->add_option("--cpu-frames", fr->cpuFrames, "CPU-twin frames timed per technique")->capture_default_str()->check(CLI::Range(1, 1000));
  frame->add_option("--warmup", fr->warmup, "GL frames drawn before timing")->capture_default_str()->check(CLI::Range(0, 1000));
  frame->add_option("--backends", fr->backends, "GL backends")->delimiter(',')->capture_default_str();
  frame->add_option("--env,-e", fr->env, "environment")->capture_default_str();
  frame->add_option("--json", fr->json, jsonHelp)->check(nonEmpty);
  out.push_back({frame, [fr] { return report::runFrameBench(*fr); }});

  auto li = std::make_shared<report::LightsBenchOptions>();
  auto* lights = bench.add_subcommand("lights", "the rig-lit techniques against their exact reference at each sweep value; frame times");
  lights->add_option("--width", li->width)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
  lights->add_option("--height", li->height)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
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
  auto* shb = bench.add_subcommand("sh", "SH projection time against order: direct float/double and FFT sums, against streaming the texels; SH rotation against reprojection");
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
  glossy->add_option("--levels", gl->levels, "levels of the chain")->capture_default_str()->check(chainLevelsFlag(12));
  glossy->add_option("--samples", gl->samples, "texels per level checked against brute force; the chain lookups take 32 directions a sample (at most 6 size^2 and 4096)")->capture_default_str()->check(CLI::Range(4, 100000));
  glossy->add_option("--runs", gl->runs, "timed runs (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  glossy->add_option("--ggx-samples", gl->ggxSamples, "FIS samples per texel of the GGX chain")->capture_default_str()->check(CLI::Range(1, 65536));
  glossy->add_option("--max-error", gl->maxError, "the budget the level table marks its choice for")->capture_default_str()->check(aboveZero("0.01"));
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

  auto al = std::make_shared<report::AreaLightsBenchOptions>();
  auto* area = bench.add_subcommand("area-lights", "specular from rect, sphere and tube lights: each approximation against the exact integral, and its frame against a point light's");
  area->add_option("--roughness", al->roughness, "perceptual roughness values")->delimiter(',')->capture_default_str();
  area->add_option("--views", al->views, "the camera's elevation over the plane, degrees")->delimiter(',')->capture_default_str();
  area->add_option("--elevations", al->elevations, "above | grazing | straddling")->delimiter(',')->capture_default_str();
  area->add_option("--objects", al->objects, "plane | sphere")->delimiter(',')->capture_default_str();
  area->add_option("--lights", al->lights, "rect | sphere | tube (tube on request: its reference costs about a rect's)")->delimiter(',')->capture_default_str();
  area->add_option("--width", al->width, "frame width of the error figures")->capture_default_str()->check(CLI::Range(8, 1024));
  area->add_option("--height", al->height, "frame height of the error figures")->capture_default_str()->check(CLI::Range(8, 1024));
  area->add_option("--frames", al->frames, "timed GL frames (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  area->add_option("--time-width", al->timeWidth, "frame width of the timing")->capture_default_str()->check(CLI::Range(8, 4096));
  area->add_option("--time-height", al->timeHeight, "frame height of the timing")->capture_default_str()->check(CLI::Range(8, 4096));
  area->add_option("--backend", al->backend, "GL backend of the timing (none: no frame times)")->capture_default_str();
  area->add_option("--cache", al->cache, "folder for references kept between runs");
  area->add_option("--json", al->json, jsonHelp)->check(nonEmpty);
  out.push_back({area, [al] { return report::runAreaLightsBench(*al); }});

  auto rf = std::make_shared<report::ReferencesBenchOptions>();
  auto* refs = bench.add_subcommand("references", "each kind of reference's cost per object pixel and own error, beside its CPU twin's cost");
  refs->add_option("--config,-c", rf->config, "config for the scene")->capture_default_str();
  refs->add_option("--env,-e", rf->env, "environment (default: the config's)");
  refs->add_option("--techniques,-t", rf->techniques, "techniques with a reference, as configured (default: one per reference kind)")->delimiter(',');
  refs->add_option("--width", rf->width)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
  refs->add_option("--height", rf->height)->capture_default_str()->check(CLI::Range(limits::kMinFrameSide, limits::kMaxFrameSide));
  refs->add_option("--runs", rf->runs, "CPU-twin frames timed (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  refs->add_option("--json", rf->json, jsonHelp)->check(nonEmpty);
  out.push_back({refs, [rf] { return report::runReferencesBench(*rf); }});

  auto st = std::make_shared<report::StartupBenchOptions>();
  auto* startup = bench.add_subcommand("startup", "each command's start-up and peak memory against a program that does nothing");
  startup->add_option("--runs", st->runs, "fresh processes per command (median)")->capture_default_str()->check(CLI::Range(1, 1000));
  startup->add_option("--before", st->before, "another shadelab binary to time in the same run (e.g. main's)");
  startup->add_option("--time-limit", st->timeLimitS, "seconds a command may run before it is killed and named")
      ->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  startup->add_option("--env,-e", st->env, "environment for eval/render and the decode figure")->capture_default_str();
  startup->add_flag("!--no-memory", st->memory, "skip the glossy commands' peak-memory table");
  startup->add_option("--json", st->json, jsonHelp)->check(nonEmpty);
  out.push_back({startup, [st] { return report::runStartupBench(*st); }});

  auto me = std::make_shared<report::MemoryBenchOptions>();
  me->budgetMb = double(limits::kMemoryBudgetMiB);
  auto* memory = bench.add_subcommand("memory", "peak memory of the largest renders within the limits against the budget");
  memory->add_option("--size", me->size, "the largest render, WxH (the limit: 16 Mi pixels)")->capture_default_str();
  memory->add_option("--all-size", me->allSize, "size of `render -t all` against one technique")->capture_default_str();
  memory->add_option("--backends", me->backends, "backends of the largest render")->delimiter(',')->capture_default_str();
  memory->add_option("--before", me->before, "another shadelab binary to measure in the same run (e.g. main's)");
  memory->add_option("--time-limit", me->timeLimitS, "seconds a command may run before it is killed and named")
      ->capture_default_str()->check(CLI::Range(1.0, 86400.0));
  memory->add_option("--env,-e", me->env, "environment (default: an 8192x4096 map made for the run, the largest input)");
  memory->add_flag("!--quick", me->full, "only the renders (not compare, bench and prefilter at their limits)");
  memory->add_option("--json", me->json, jsonHelp)->check(nonEmpty);
  out.push_back({memory, [me] { return report::runMemoryBench(*me); }});

  addBenchPeersCommand(bench, out);
}

}  // namespace

void addBenchCommands(CLI::App& app, Subcommands& out) {
  auto b = std::make_shared<BenchFlags>();
  auto* bench = app.add_subcommand("bench", "speed against accuracy: every technique x sweep x environment; CSV, JSON, charts, HTML report");
  addAdviseCommand(app, out);  // listed after bench in --help, as docs/cli.md has it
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
  bench->add_option("--precompute-cache", b->precomputeCache,
                    "folder for precomputes kept between runs (default: $SHADELAB_PRECOMPUTE_CACHE, else OUT/precompute-cache)");
  bench->add_flag("--no-cache", b->noCache, "render every reference and make every precompute again, keep none");
  addBenchmarks(*bench, out);  // `bench <name>`: before `bench` itself, which runs when none is named
  bench->require_subcommand(0, 1);
  out.push_back({bench, [b] { return runBench(*b); }});
}

}  // namespace shadelab::cli
