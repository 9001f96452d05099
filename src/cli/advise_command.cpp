#include "cli/advise_command.h"
#include "cli/cache_flags.h"
#include "cli/sweep_progress.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "config/config.h"
#include "core/error.h"
#include "core/exit_codes.h"
#include "core/limits.h"
#include "core/paths.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/measurement_row.h"
#include "report/precompute_store.h"
#include "report/results.h"
#include "report/sweep.h"
#include "technique/registry.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

struct AdviseFlags {
  std::string env, results, kind, config = shadelab::dataDir() + "/config/default.toml";
  std::string metric = "rel_rmse", cache, minimise, elevation;
  double maxError = -1;
  bool json = false;
  PrecomputeCacheFlags precomputes;
};

bool kindMatches(const std::string& kind, const std::string& family) {
  if (kind.empty()) return true;
  if (kind == "reflection") return family == "reflection";
  if (kind == "irradiance") return family == "irradiance";
  if (kind == "glossy") return family == "glossy";
  if (kind == "lights") return family == "lighting";
  if (kind == "area-lights") return false;  // its own path: runAdviseAreaLights
  throw Error("--kind " + kind + ": expected irradiance, reflection, glossy, lights or area-lights");
}

// The reference's own error in the advisor's measure (the bound the choice's figure carries).
double refErrorOf(const report::Measurement& m, const std::string& metric) {
  return metric == "display_rmse" ? m.refDisplayRmse : m.refRelRmse;
}

// ------------------------------------------------------------------------------ advise --minimise
// "The fewest numbers": per environment (and over a folder of them, each setting by its worst
// error on any), the smallest (or fastest) setting within the budget, the runner-up (the best of
// another technique), and the Pareto front of cost against error.
struct Pick {
  report::Measurement m;
  double error = 0, refError = 0;
};

double costOf(const report::Measurement& m, bool bytes) { return bytes ? double(m.bytes) : report::totalMs(m); }

std::string settingOf(const report::Measurement& m) {
  return m.technique + " " + (m.param.empty() ? std::string("defaults") : m.param + "=" + m.value);
}

json pickJson(const Pick& p, const char* rank) {
  json r = report::measurementJson(p.m);
  r["rank"] = rank;
  r["floats"] = p.m.bytes / sizeof(float);
  r["error_with_reference"] = p.error + p.refError;
  return r;
}

// One environment's rows, or the worst over several (same technique and setting).
std::vector<Pick> picksOf(const std::vector<std::vector<report::Measurement>>& perEnv, const std::string& metric) {
  std::vector<Pick> out;
  std::map<std::string, size_t> at;
  for (const auto& rows : perEnv)
    for (const report::Measurement& m : rows) {
      const std::string k = m.technique + "|" + m.param + "|" + m.value;
      const double e = report::errorOf(m, metric), r = refErrorOf(m, metric);
      auto it = at.find(k);
      if (it == at.end()) {
        at[k] = out.size();
        out.push_back({m, e, r});
        continue;
      }
      Pick& p = out[it->second];
      p.m.bytes = std::max(p.m.bytes, m.bytes);
      p.m.precomputeMs = std::max(p.m.precomputeMs, m.precomputeMs);
      if (e > p.error) p.error = e, p.m.env = m.env;
      p.refError = std::max(p.refError, r);
    }
  return out;
}

// Prints (or adds to doc) the choice, runner-up and front of `picks`; true when one is within budget.
bool minimiseOne(const std::string& where, const std::vector<Pick>& picks, const AdviseFlags& f, bool bytes, json& doc) {
  std::vector<Pick> ok;
  for (const Pick& p : picks)
    if (p.error + p.refError <= f.maxError) ok.push_back(p);
  std::sort(ok.begin(), ok.end(), [&](const Pick& a, const Pick& b) {
    const double ca = costOf(a.m, bytes), cb = costOf(b.m, bytes);
    if (ca != cb) return ca < cb;
    if (a.error != b.error) return a.error < b.error;
    return !a.m.param.empty() < !b.m.param.empty();  // the same figures: the defaults first
  });
  json out = {{"where", where}, {"picks", json::array()}, {"front", json::array()}};
  std::vector<std::pair<const Pick*, const char*>> chosen;
  if (!ok.empty()) {
    chosen.push_back({&ok[0], "choice"});
    // The runner-up: the smallest of another representation (another technique) within budget.
    for (size_t i = 1; i < ok.size(); ++i)
      if (ok[i].m.technique != ok[0].m.technique) {
        chosen.push_back({&ok[i], "runner-up"});
        break;
      }
  }
  for (const auto& [p, rank] : chosen) out["picks"].push_back(pickJson(*p, rank));
  std::vector<report::Measurement> rows;
  for (const Pick& p : picks) rows.push_back(p.m), rows.back().relRmse = p.error, rows.back().displayRmse = p.error;
  std::vector<size_t> front = report::paretoFront(rows, bytes, f.metric);
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) { return costOf(rows[a], bytes) < costOf(rows[b], bytes); });
  for (size_t i : front) out["front"].push_back(pickJson(picks[i], "front"));
  if (!f.json) {
    const char* unit = bytes ? "floats" : "ms";
    if (ok.empty()) std::printf("%s: nothing is within %s %g\n", where.c_str(), f.metric.c_str(), f.maxError);
    else std::printf("%s: the %s within %s %g:\n", where.c_str(), bytes ? "smallest" : "fastest", f.metric.c_str(), f.maxError);
    for (const auto& [p, rank] : chosen)
      std::printf("  %-10s %-40s %8.4g %-6s %s %.4g (reference's own %.2g)\n", rank, settingOf(p->m).c_str(),
                  bytes ? double(p->m.bytes) / sizeof(float) : report::totalMs(p->m), unit, f.metric.c_str(), p->error, p->refError);
    std::printf("  Pareto front, %s against %s (no other setting is both smaller and more accurate):\n", unit, f.metric.c_str());
    for (size_t i : front)
      std::printf("    %8.4g %-6s %-40s %s %.4g\n", bytes ? double(picks[i].m.bytes) / sizeof(float) : report::totalMs(picks[i].m), unit,
                  settingOf(picks[i].m).c_str(), f.metric.c_str(), picks[i].error);
  }
  doc["results"].push_back(out);
  return !ok.empty();
}

// The environments of --env: a file, or every .exr and .hdr in a folder (sorted).
std::vector<std::string> adviseEnvs(const std::string& env) {
  if (!fs::is_directory(env)) return {env};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(env)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (e.is_regular_file() && (ext == ".exr" || ext == ".hdr")) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(env + ": a folder with no .exr or .hdr environment in it");
  return out;
}

// The sweep advise measures when no --results are given: the kind's techniques on osmesa.
std::vector<report::Measurement> adviseSweep(const AdviseFlags& f, const std::vector<std::string>& envs) {
  report::SweepOptions o;
  o.envs = envs;
  o.backends = {"osmesa"};
  o.cacheDir = f.cache;
  o.precomputeCacheDir = f.precomputes.folder();
  const LabConfig c = loadConfig(f.config, {}, registryCatalog());
  for (const Technique& t : techniques())
    if (kindMatches(f.kind, t.family)) o.techniques.push_back(t.name);
  SweepProgress progress(f.json);
  o.progressLine = &progress.line;
  std::vector<std::pair<std::string, std::string>> unmeasured;
  o.unmeasured = &unmeasured;
  std::vector<report::Measurement> rows = report::runSweep(c, o, std::ref(progress), nullptr);
  // Not a candidate: its frame would be black against a black reference.
  if (!f.json)
    for (const auto& [name, why] : unmeasured) std::printf("not measured: %s (%s)\n", name.c_str(), why.c_str());
  return rows;
}

int runAdviseMinimise(const AdviseFlags& f) {
  const bool bytes = f.minimise == "bytes";
  const std::vector<std::string> envs = adviseEnvs(f.env);
  std::vector<std::vector<report::Measurement>> perEnv;
  if (!f.results.empty()) {
    for (const std::string& e : envs) perEnv.push_back(report::readBenchResults(f.results, fs::path(e).stem().string()));
  } else {
    const std::vector<report::Measurement> rows = adviseSweep(f, envs);
    for (const std::string& e : envs) {
      perEnv.emplace_back();
      for (const auto& m : rows)
        if (m.env == e) perEnv.back().push_back(m);
    }
  }
  for (auto& rows : perEnv)
    rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const report::Measurement& m) { return !kindMatches(f.kind, m.family) || m.exact; }),
               rows.end());
  json doc = {{"env", f.env}, {"max_error", f.maxError}, {"kind", f.kind.empty() ? "any" : f.kind}, {"metric", f.metric},
              {"minimise", f.minimise}, {"results", json::array()},
              {"error", f.metric + " over the object's pixels against the reference, plus the reference's own error; over "
                                   "several environments the worst"}};
  bool all = true;
  for (size_t i = 0; i < envs.size(); ++i)
    all = minimiseOne(fs::path(envs[i]).stem().string(), picksOf({perEnv[i]}, f.metric), f, bytes, doc) && all;
  if (envs.size() > 1)
    all = minimiseOne("all " + std::to_string(envs.size()) + " environments (worst of each)", picksOf(perEnv, f.metric), f, bytes, doc) && all;
  if (f.json) std::cout << doc.dump(2) << "\n";
  return all ? exitcode::kOk.code : exitcode::kAdviseNone.code;
}

// "The cheapest area-light shading within N codes": per light kind, the approximations of `bench
// area-lights` whose worst error over every cell (plus the reference's own there) is within the
// budget, cheapest GL frame (over a point light's) first.
int runAdviseAreaLights(const AdviseFlags& f) {
  json rows;
  if (!f.results.empty()) {
    const std::string text = limits::readTextFile(f.results, limits::kMaxResultsBytes, "a bench area-lights --json file");
    json doc;
    try {
      doc = json::parse(text);
    } catch (const json::exception& e) {
      throw Error(f.results + ": not JSON (" + e.what() + ")");
    }
    if (!doc.is_object() || doc.value("benchmark", "") != "area-lights" || !doc.contains("rows") || !doc["rows"].is_array())
      throw Error(f.results + ": not the output of `shadelab bench area-lights --json`");
    if (!doc.contains("schema") || doc["schema"] != report::BenchDoc::kSchema)
      throw Error(f.results + ": schema " + limits::echo(doc.value("schema", json()).dump()) + " is not one this shadelab reads (" +
                  report::BenchDoc::kSchema + ")");
    rows = doc["rows"];
  } else {
    report::AreaLightsBenchOptions o;
    o.cache = f.cache;
    rows = report::runAreaLightsBench(o).rows();  // its tables unprinted: the choice is what advise prints
  }
  struct Pick {
    std::string light, name;
    double worst = 0, refWorst = 0, overPoint = -1;
  };
  std::map<std::string, Pick> picks;  // light|case
  try {
    for (const json& r : rows) {
      const std::string table = r.at("table");
      if (table == "area_lights") {
        if (!f.elevation.empty() && r.at("elevation").get<std::string>() != f.elevation) continue;
        Pick& p = picks[r.at("light").get<std::string>() + "|" + r.at("case").get<std::string>()];
        p.light = r.at("light"), p.name = r.at("case");
        p.worst = std::max(p.worst, r.at(f.metric).get<double>());
        p.refWorst = std::max(p.refWorst, r.at(f.metric == "display_rmse" ? "ref_display_rmse" : "ref_rel_rmse").get<double>());
      } else if (table == "area_lights_frame") {
        picks[r.at("light").get<std::string>() + "|" + r.at("case").get<std::string>()].overPoint = r.at("over_point");
      }
    }
  } catch (const json::exception& e) {
    throw Error((f.results.empty() ? std::string("the measured rows") : f.results) + ": a row lacks a field (" + e.what() + ")");
  }
  std::map<std::string, std::vector<Pick>> byLight;
  for (const auto& [key, p] : picks) {
    if (p.name.empty()) continue;
    if (p.overPoint < 0) throw Error("no GL frame time for " + p.light + " " + p.name + ": measure with a --backend");
    byLight[p.light].push_back(p);
  }
  json doc = {{"kind", "area-lights"}, {"max_error", f.maxError}, {"metric", f.metric}, {"elevation", f.elevation.empty() ? "any" : f.elevation},
              {"error", "the worst " + f.metric + " over every cell of `bench area-lights` (object pixels, against the exact "
                        "integral over the light), plus the reference's own there"},
              {"cost", "GL frame over a point light's, same run"}, {"lights", json::object()}};
  bool all = true;
  for (auto& [light, list] : byLight) {
    std::sort(list.begin(), list.end(), [](const Pick& a, const Pick& b) { return a.overPoint < b.overPoint; });
    json within = json::array();
    for (const Pick& p : list)
      if (p.worst + p.refWorst <= f.maxError)
        within.push_back({{"case", p.name}, {"worst", p.worst}, {"reference_own", p.refWorst}, {"over_point", p.overPoint}});
    doc["lights"][light] = within;
    if (f.json) continue;
    if (within.empty()) {
      all = false;
      const Pick& best = *std::min_element(list.begin(), list.end(), [](const Pick& a, const Pick& b) { return a.worst < b.worst; });
      std::printf("%s light: nothing measured is within %s %g; the most accurate is %s (worst %.3g, %.2fx a point light)\n",
                  light.c_str(), f.metric.c_str(), f.maxError, best.name.c_str(), best.worst, best.overPoint);
      continue;
    }
    std::printf("%s light, within %s %g over every cell%s:\n", light.c_str(), f.metric.c_str(), f.maxError,
                f.elevation.empty() ? "" : (" with the light " + f.elevation).c_str());
    for (size_t i = 0; i < within.size() && i < 2; ++i)
      std::printf("  %-10s %-34s worst %.3g (reference's own %.2g)  %.2fx a point light's frame\n", i == 0 ? "choice" : "runner-up",
                  within[i]["case"].get<std::string>().c_str(), within[i]["worst"].get<double>(),
                  within[i]["reference_own"].get<double>(), within[i]["over_point"].get<double>());
  }
  if (f.json) {
    for (const auto& [light, within] : doc["lights"].items()) all = all && !within.empty();
    std::cout << doc.dump(2) << "\n";
  }
  return all ? exitcode::kOk.code : exitcode::kAdviseNone.code;
}

int runAdvise(const AdviseFlags& f) {
  report::errorOf(report::Measurement{}, f.metric);  // a known measure
  if (!f.minimise.empty() && f.minimise != "bytes" && f.minimise != "time")
    throw Error("--minimise " + limits::echo(f.minimise) + ": expected bytes or time");
  if (!(f.maxError > 0) || !std::isfinite(f.maxError))
    throw Error("--max-error must be a finite number above 0 (a relative RMSE, e.g. 0.01 for 1%, or code values with --metric display_rmse)");
  kindMatches(f.kind, "");  // a known kind
  if (f.kind == "area-lights") {
    if (!f.minimise.empty()) throw Error("--minimise: not with --kind area-lights (it chooses by frame time)");
    if (!f.elevation.empty() && f.elevation != "above" && f.elevation != "grazing" && f.elevation != "straddling")
      throw Error("--elevation " + limits::echo(f.elevation) + ": expected above, grazing or straddling");
    return runAdviseAreaLights(f);
  }
  if (!f.elevation.empty()) throw Error("--elevation: only with --kind area-lights");
  if (f.env.empty()) throw Error("--env is required (except with --kind area-lights)");
  if (!f.minimise.empty()) return runAdviseMinimise(f);
  std::vector<report::Measurement> rows;
  const std::string envStem = fs::path(f.env).stem().string();
  if (!f.results.empty()) {
    rows = report::readBenchResults(f.results, envStem);
  } else {
    rows = adviseSweep(f, {f.env});
    for (report::Measurement& m : rows) m.env = envStem;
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
      json r = report::measurementJson(s[i]);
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
      for (size_t i = 0; i < doc[by].size(); ++i) {
        const json& r = doc[by][i];
        const report::Measurement m = report::measurementFrom(r, std::string(by) + "[" + std::to_string(i) + "]");
        std::printf("  %-10s %-22s %s%s%s  %s %.4g (reference's own %.2g)  total %.2f ms  precompute %.1f ms  %zu bytes\n",
                    r["rank"].get<std::string>().c_str(), m.technique.c_str(), m.param.c_str(), m.param.empty() ? "defaults" : "=",
                    m.value.c_str(), f.metric.c_str(), err(m), refErrorOf(m, f.metric), report::totalMs(m), m.precomputeMs, m.bytes);
      }
    }
  }
  return ok.empty() ? exitcode::kAdviseNone.code : exitcode::kOk.code;
}

}  // namespace

void addAdviseCommand(CLI::App& app, Subcommands& out) {
  auto a = std::make_shared<AdviseFlags>();
  auto* advise = app.add_subcommand("advise", "the cheapest technique and parameters whose measured error is within a budget");
  advise->add_option("--env,-e", a->env, "environment (required, except with --kind area-lights)");
  advise->add_option("--max-error", a->maxError, "error budget in the --metric's units, e.g. 0.01")->required();
  advise->add_option("--metric", a->metric, "rel_rmse (linear) | display_rmse (8-bit sRGB code values)")->capture_default_str();
  advise->add_option("--cache", a->cache, "folder for references kept between runs when measuring now");
  advise->add_option("--kind", a->kind, "irradiance | reflection | glossy | lights | area-lights (the approximations of `bench area-lights`)");
  advise->add_option("--minimise", a->minimise, "bytes | time: the smallest (fastest) setting within the budget, its runner-up "
                                                "(another technique) and the Pareto front; --env may then be a folder of maps");
  advise->add_option("--elevation", a->elevation, "--kind area-lights: only the cells with the light above | grazing | straddling the horizon");
  advise->add_option("--results", a->results, "a bench.json (area-lights: a `bench area-lights --json` file) to choose from (default: measure now)");
  advise->add_option("--config,-c", a->config, "config for the scene when measuring")->capture_default_str();
  advise->add_flag("--json", a->json, "print JSON");
  a->precomputes.add(advise, "make every precompute again and keep none, when measuring now (references: --cache)");
  out.push_back({advise, [a] { return runAdvise(*a); }});
}

}  // namespace shadelab::cli
