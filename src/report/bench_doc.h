// One schema for every benchmark's JSON (`shadelab bench` and each `shadelab bench <name>`):
//   {"schema": "shadelab-bench/1", "benchmark": NAME, "question": the one question it answers,
//    "settings": the flags it ran with, "machine": {online_cpus, omp_threads, load_average_1m},
//    "fields": {key: meaning} for every key its rows use, "rows": [{"table": T, key: value, ...}],
//    ...}   (a benchmark may add top-level entries of its own: the sweep's techniques and images)
// Every row key is one of benchFields(), the one vocabulary (units in the name: _ms, _mb, _deg),
// so a figure has the same name and meaning in every benchmark; toJson() refuses any other key.
#pragma once
#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <string_view>

#include "core/diff.h"

namespace shadelab::report {

using Json = nlohmann::ordered_json;

struct BenchField {
  std::string_view key, meaning;
};
std::span<const BenchField> benchFields();
const BenchField* findBenchField(std::string_view key);  // nullptr: not in the vocabulary

class BenchDoc {
 public:
  static constexpr const char* kSchema = "shadelab-bench/1";
  BenchDoc(std::string benchmark, std::string question);
  Json& settings() { return settings_; }
  void set(const std::string& key, Json value) { extra_[key] = std::move(value); }
  // Appends a row of table `table`; its keys must be in the vocabulary (checked by toJson).
  void add(const std::string& table, const Json& row);
  const Json& rows() const { return rows_; }
  // The whole document; an unknown row key is a bug (InternalError), a non-finite figure a
  // measurement that went wrong (Error): nothing is written for either.
  Json toJson() const;
  // Writes toJson() to `path` whole or not at all (core/output_set.h).
  void write(const std::string& path) const;

 private:
  std::string benchmark_, question_;
  Json settings_ = Json::object(), extra_ = Json::object(), rows_ = Json::array();
};

// The error figures of core/diff.h under their vocabulary names (display ones when measured).
Json diffFields(const DiffStats& d);

}  // namespace shadelab::report
