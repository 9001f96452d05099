#include "report/results.h"

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "report/bench_doc.h"
#include "report/measurement_row.h"

namespace shadelab::report {
using json = Json;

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
    const std::string where = name + ": rows[" + std::to_string(i) + "]";
    Measurement m = measurementFrom(rs[i], where);  // every row checked, whichever environment it is of
    if (m.env == envStem) rows.push_back(std::move(m));
  }
  if (rows.empty()) throw Error(name + ": no measurements for environment '" + limits::echo(envStem) + "'");
  return rows;
}

std::vector<Measurement> readBenchResults(const std::string& path, const std::string& envStem) {
  return parseBenchResults(limits::readTextFile(path, limits::kMaxResultsBytes, "a bench.json"), path, envStem);
}

}  // namespace shadelab::report
