#include "cli/bench_command.h"
#include "cli/background_write.h"
#include "cli/bench_peers_command.h"
#include "cli/cache_flags.h"
#include "cli/sweep_progress.h"
#include "cli/validators.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cctype>
#include <chrono>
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
#include "report/bench_printer.h"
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

// The report's case images (three small PNGs a case) written while bench/report.py draws, on a
// thread of their own (cli/background_write.h): zlib on a core matplotlib leaves idle, rather
// than between the timed cases (where a thread would take a core from the frames being timed).
// Held in memory up to kHeldImageBytes; past it, each is written at once.
constexpr size_t kHeldImageBytes = size_t(256) << 20;

class HeldWrites {
 public:
  // job writes a file from images of `bytes` in all.
  void add(size_t bytes, std::function<void()> job) {
    if (held_ + bytes > kHeldImageBytes) return job();
    held_ += bytes;
    jobs_.push_back(std::move(job));
  }
  void start() { writing_.start(std::move(jobs_)); }
  // Waits for the writes; what one threw is thrown here.
  void finish() { writing_.finish(); }

 private:
  std::vector<std::function<void()>> jobs_;
  size_t held_ = 0;
  BackgroundWrite writing_;
};

struct BenchFlags {
  std::string config = shadelab::dataDir() + "/config/default.toml", out = "out/report";
  std::vector<std::string> envs, techniques, backends{"osmesa", "egl"};
  std::string size = "192x108", cache;
  int frames = 5;
  bool json = false, noReport = false;
  PrecomputeCacheFlags precomputes;  // its --no-cache keeps no reference either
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
  o.cacheDir = f.precomputes.none ? "" : (f.cache.empty() ? (out / "reference-cache").string() : f.cache);
  // And precomputes (report/precompute_store.h), in the folder render keeps them in.
  o.precomputeCacheDir = f.precomputes.folder();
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
  HeldWrites held;
  const float exposure = c.output.exposure;
  const ToneMap tonemap = c.output.tonemap;
  auto writeLater = [&](Image image, const std::string& file, bool display) {
    auto im = std::make_shared<const Image>(std::move(image));
    held.add(im->pixels.size() * sizeof(glm::vec3), [im, path = set.stage(file), display, exposure, tonemap] {
      if (display) writePngDisplay(*im, path);
      else writePng(*im, path, exposure, tonemap);
    });
  };
  auto rows = report::runSweep(c, o, std::ref(progress), [&](const report::Measurement& m, const report::CaseImages& im) {
    const std::string base = m.technique + "-" + label.at(m.env) + (m.param.empty() ? "" : "--" + fileSafe(m.param + "-" + m.value));
    std::string stem = base;
    for (int k = 2; !stems.insert(stem).second; ++k) stem = base + "-" + std::to_string(k);  // two values, one file name
    writeLater(im.render, "img/" + stem + ".png", false);
    if (m.param.empty() || im.ownReference) writeLater(im.reference, "img/" + stem + "-reference.png", false);
    if (m.param.empty()) defaultsReference = "img/" + stem + "-reference.png";
    writeLater(errorHeatmap(im.render, im.reference, -5.0f, 0.0f, &im.mask), "img/" + stem + "-error.png", true);
    json entry = {{"technique", m.technique}, {"env", label.at(m.env)}, {"param", m.param}, {"value", m.value},
                  {"own_reference", im.ownReference}, {"render", "img/" + stem + ".png"},
                  {"reference", m.param.empty() || im.ownReference ? "img/" + stem + "-reference.png" : defaultsReference},
                  {"error", "img/" + stem + "-error.png"}};
    caseImages.push_back(entry);
    if (m.param.empty())
      images.push_back({{"technique", m.technique}, {"env", label.at(m.env)}, {"render", entry["render"]},
                        {"reference", entry["reference"]}, {"error", entry["error"]}});
  });
  held.start();  // the images, while the rest is written and drawn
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
  held.finish();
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


// One flag of a benchmark's table (report/bench_flag.h) on its CLI11 subcommand.
void bindFlag(CLI::App& app, const report::BenchFlag& f) {
  using Check = report::BenchFlag::Check;
  if (bool* const* b = std::get_if<bool*>(&f.target)) {
    app.add_flag(f.names, **b, f.help);
    return;
  }
  CLI::Option* opt = std::visit([&](auto* target) { return app.add_option(f.names, *target, f.help); }, f.target);
  const bool list = std::holds_alternative<std::vector<std::string>*>(f.target) || std::holds_alternative<std::vector<int>*>(f.target) ||
                    std::holds_alternative<std::vector<double>*>(f.target);
  if (list && f.commaList) opt->delimiter(',');
  if (f.showDefault) opt->capture_default_str();
  if (f.check == Check::Range) {
    if (std::holds_alternative<int*>(f.target)) opt->check(CLI::Range(int(f.lo), int(f.hi)));
    else opt->check(CLI::Range(f.lo, f.hi));
  } else if (f.check == Check::ChainLevels) {
    opt->check(chainLevelsFlag(int(f.hi)));
  } else if (f.check == Check::AboveZero) {
    opt->check(aboveZero(f.example));
  }
}

// A file a benchmark writes (--json, --csv), checked before it runs: a device, FIFO or link is
// refused now, not after minutes of measuring.
CLI::Validator outputFileFlag() {
  return CLI::Validator(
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
}

// `shadelab bench NAME` for a benchmark of report/benchmarks.h: its options' flags from their
// table, --json and --csv, and one printer for whatever rows it returns (report/bench_printer.h).
template <class Options>
void addBenchmark(CLI::App& bench, Subcommands& out, report::BenchDoc (*run)(const Options&)) {
  auto o = std::make_shared<Options>();
  auto files = std::make_shared<std::pair<std::string, std::string>>();  // --json, --csv
  CLI::App* app = bench.add_subcommand(Options::kName, Options::kAbout);
  for (const report::BenchFlag& f : o->flags()) bindFlag(*app, f);
  app->add_option("--json", files->first, "also write the figures to this JSON file (the schema of report/bench_doc.h)")
      ->check(outputFileFlag());
  app->add_option("--csv", files->second, "also write the rows to this CSV file (a column a key, \"table\" first)")
      ->check(outputFileFlag());
  out.push_back({app, [o, files, run] {
                   const report::BenchDoc doc = run(*o);
                   std::fputs(report::benchText(doc).c_str(), stdout);
                   if (!files->first.empty()) doc.write(files->first), std::printf("wrote %s\n", files->first.c_str());
                   if (!files->second.empty())
                     report::writeWholeFile(files->second, report::benchCsv(doc)), std::printf("wrote %s\n", files->second.c_str());
                   if (!doc.failure().empty()) throw Error(doc.failure());
                   return 0;
                 }});
}

// `shadelab bench <name>`: the benchmarks of report/benchmarks.h, each a CLI11 subcommand of
// `bench` with its options' defaults as the registry or the benchmark states them.
void addBenchmarks(CLI::App& bench, Subcommands& out) {
  addBenchmark(bench, out, &report::runFrameBench);
  addBenchmark(bench, out, &report::runLightsBench);
  addBenchmark(bench, out, &report::runIrradianceBench);
  addBenchmark(bench, out, &report::runShBench);
  addBenchmark(bench, out, &report::runGlossyBench);
  addBenchmark(bench, out, &report::runSplitSumBench);
  addBenchmark(bench, out, &report::runAreaLightsBench);
  addBenchmark(bench, out, &report::runReferencesBench);
  addBenchmark(bench, out, &report::runStartupBench);
  addBenchmark(bench, out, &report::runMemoryBench);
  addBenchPeersCommand(bench, out);
}

}  // namespace

void addBenchCommand(CLI::App& app, Subcommands& out) {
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
  b->precomputes.add(bench, "render every reference and make every precompute again, keep none");
  addBenchmarks(*bench, out);  // `bench <name>`: before `bench` itself, which runs when none is named
  bench->require_subcommand(0, 1);
  out.push_back({bench, [b] { return runBench(*b); }});
}

}  // namespace shadelab::cli
