#include "report/results.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/limits.h"
#include "report/bench_doc.h"
#include "technique/registry.h"

namespace shadelab::report {
using json = nlohmann::json;

namespace {

struct Row {
  const json& j;
  std::string where;  // "NAME: rows[i]"
  const json& at(const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) throw Error(where + " has no \"" + key + "\" (not a bench.json of this version of `shadelab bench`: run it again)");
    return *it;
  }
  std::string str(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) throw Error(where + "." + key + " must be a string");
    return v.get<std::string>();
  }
  // Times may be -1 (not measured); everything else is >= 0.
  double num(const char* key, double lo) const {
    const json& v = at(key);
    if (!v.is_number()) throw Error(where + "." + key + " must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > 1e300) throw Error(where + "." + key + " must be a finite number >= " + std::to_string(int(lo)));
    return d;
  }
  size_t count(const char* key) const {
    const json& v = at(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
      throw Error(where + "." + key + " must be a whole number >= 0");
    return v.get<size_t>();
  }
  bool flag(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) throw Error(where + "." + key + " must be true or false");
    return v.get<bool>();
  }
};

}  // namespace

std::vector<Measurement> parseBenchResults(const std::string& text, const std::string& name, const std::string& envStem) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const std::exception& e) {
    // nlohmann's "[json.exception.parse_error.101] " prefix says nothing to a user.
    std::string why = e.what();
    if (why.rfind("[json.exception.", 0) == 0 && why.find("] ") != std::string::npos) why = why.substr(why.find("] ") + 2);
    throw Error(name + ": not a bench.json (" + limits::oneLine(why) + ")");
  }
  if (!doc.is_object() || !doc.contains("rows") || !doc["rows"].is_array())
    throw Error(name + ": not a bench.json (expected an object with a \"rows\" array)");
  // Its schema: a file of another version may mean other things by the same keys.
  const auto schema = doc.find("schema");
  if (schema == doc.end())
    throw Error(name + ": has no \"schema\" (not a bench.json of this version of `shadelab bench`: run it again)");
  if (!schema->is_string() || schema->get<std::string>() != BenchDoc::kSchema)
    throw Error(name + ": schema " + (schema->is_string() ? "'" + limits::echo(schema->get<std::string>()) + "'" : limits::echo(schema->dump())) +
                " is not one this shadelab reads (" + BenchDoc::kSchema + ")");
  std::vector<Measurement> rows;
  const json& rs = doc["rows"];
  for (size_t i = 0; i < rs.size(); ++i) {
    const Row r{rs[i], name + ": rows[" + std::to_string(i) + "]"};
    if (!rs[i].is_object()) throw Error(r.where + " must be an object");
    if (r.str("env") != envStem) continue;
    Measurement m;
    m.technique = r.str("technique");
    m.family = r.str("family");
    // A technique of this shadelab, of its own family: the advisor recommends it by name and kind.
    const auto& ts = techniques();
    const auto t = std::find_if(ts.begin(), ts.end(), [&](const Technique& x) { return x.name == m.technique; });
    if (t == ts.end())
      throw Error(r.where + ".technique '" + limits::echo(m.technique) + "' is no technique of this shadelab (`shadelab list` names them)");
    if (m.family != t->family)
      throw Error(r.where + ".family '" + limits::echo(m.family) + "' is not " + t->name + "'s (" + t->family + ")");
    m.env = r.str("env");
    m.param = r.str("param");
    m.value = r.str("value");
    m.precomputeMs = r.num("precompute_ms", 0);
    m.frameMsOsmesa = r.num("frame_ms_osmesa", -1);
    m.frameMsEgl = r.num("frame_ms_egl", -1);
    m.cpuMs = r.num("cpu_ms", 0);
    m.bytes = r.count("bytes");
    m.pixels = r.count("pixels");
    m.relRmse = r.num("rel_rmse", 0);
    m.maxRel = r.num("max_rel", 0);
    m.p99Rel = r.num("p99_rel", 0);
    m.maxAbsOverPeak = r.num("max_abs_over_peak", 0);
    m.displayRmse = r.num("display_rmse", 0);
    m.displayMax = r.num("display_max", 0);
    m.frameRelRmse = r.num("frame_rel_rmse", 0);
    m.twinVerdict = r.str("twin_verdict");
    if (m.twinVerdict != "" && m.twinVerdict != "PASS" && m.twinVerdict != "WARN" && m.twinVerdict != "FAIL")
      throw Error(r.where + ".twin_verdict must be \"PASS\", \"WARN\", \"FAIL\" or \"\"");
    const size_t q = r.count("reference_quality");
    if (q < 1 || q > 64) throw Error(r.where + ".reference_quality must be in [1, 64]");
    m.referenceQuality = int(q);
    m.refPixels = r.count("ref_pixels");
    m.refRelRmse = r.num("ref_rel_rmse", 0);
    m.refP99Rel = r.num("ref_p99_rel", 0);
    m.refDisplayRmse = r.num("ref_display_rmse", 0);
    m.relNearReference = r.flag("rel_near_reference");
    m.displayNearReference = r.flag("display_near_reference");
    m.referenceMs = r.num("reference_ms", 0);
    m.referenceCached = r.flag("reference_cached");
    m.exact = r.flag("exact");
    rows.push_back(m);
  }
  if (rows.empty()) throw Error(name + ": no measurements for environment '" + limits::echo(envStem) + "'");
  return rows;
}

std::vector<Measurement> readBenchResults(const std::string& path, const std::string& envStem) {
  return parseBenchResults(limits::readTextFile(path, limits::kMaxResultsBytes, "a bench.json"), path, envStem);
}

}  // namespace shadelab::report
