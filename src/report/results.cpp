#include "report/results.h"

#include <nlohmann/json.hpp>

#include <cmath>

#include "core/error.h"
#include "core/limits.h"

namespace shadelab::report {
using json = nlohmann::json;

namespace {

struct Row {
  const json& j;
  std::string where;  // "NAME: rows[i]"
  const json& at(const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) throw Error(where + " has no \"" + key + "\" (not a bench.json from `shadelab bench`)");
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
  std::vector<Measurement> rows;
  const json& rs = doc["rows"];
  for (size_t i = 0; i < rs.size(); ++i) {
    const Row r{rs[i], name + ": rows[" + std::to_string(i) + "]"};
    if (!rs[i].is_object()) throw Error(r.where + " must be an object");
    if (r.str("env") != envStem) continue;
    Measurement m;
    m.technique = r.str("technique");
    m.family = r.str("family");
    m.env = r.str("env");
    m.param = r.str("param");
    m.value = r.str("value");
    m.precomputeMs = r.num("precompute_ms", 0);
    m.frameMsOsmesa = r.num("frame_ms_osmesa", -1);
    m.frameMsEgl = r.num("frame_ms_egl", -1);
    m.cpuMs = r.num("cpu_ms", 0);
    const json& b = r.at("bytes");
    if (!b.is_number_unsigned() && !(b.is_number_integer() && b.get<long long>() >= 0))
      throw Error(r.where + ".bytes must be a whole number >= 0");
    m.bytes = b.get<size_t>();
    m.relRmse = r.num("rel_rmse", 0);
    m.maxRel = r.num("max_rel", 0);
    m.p99Rel = r.num("p99_rel", 0);
    const json& ex = r.at("exact");
    if (!ex.is_boolean()) throw Error(r.where + ".exact must be true or false");
    m.exact = ex.get<bool>();
    rows.push_back(m);
  }
  if (rows.empty()) throw Error(name + ": no measurements for environment '" + limits::echo(envStem) + "'");
  return rows;
}

std::vector<Measurement> readBenchResults(const std::string& path, const std::string& envStem) {
  return parseBenchResults(limits::readTextFile(path, limits::kMaxResultsBytes, "a bench.json"), path, envStem);
}

}  // namespace shadelab::report
