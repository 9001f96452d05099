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
#include <vector>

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
  // How the printer (report/bench_printer.h) shows table `table`: a title and its columns' keys,
  // in order; a table not shown is in the JSON and the CSV only. Tables print in this order.
  struct Layout {
    std::string table, title;
    std::vector<std::string> columns;
  };
  void show(std::string table, std::string title, std::vector<std::string> columns);
  const std::vector<Layout>& layouts() const { return layouts_; }
  // A line the printer writes before the tables: what was measured, and how.
  void note(std::string line) { notes_.push_back(std::move(line)); }
  void notef(const char* format, ...) __attribute__((format(printf, 2, 3)));  // a note as printf writes it
  const std::vector<std::string>& notes() const { return notes_; }
  // The run measured what must not be (a command over its budget): its outputs are written, then
  // the command fails with `why`.
  void fail(std::string why) { failure_ = std::move(why); }
  const std::string& failure() const { return failure_; }
  // The whole document; an unknown row key is a bug (InternalError), a non-finite figure a
  // measurement that went wrong (Error): nothing is written for either.
  Json toJson() const;
  // Writes toJson() to `path` whole or not at all (core/output_set.h).
  void write(const std::string& path) const;

 private:
  std::string benchmark_, question_;
  Json settings_ = Json::object(), extra_ = Json::object(), rows_ = Json::array();
  std::vector<Layout> layouts_;
  std::vector<std::string> notes_;
  std::string failure_;
};

// Writes `text` to `path` whole or not at all (core/output_set.h); Error naming the path.
void writeWholeFile(const std::string& path, const std::string& text);

// The error figures of core/diff.h under their vocabulary names (display ones when measured).
Json diffFields(const DiffStats& d);

}  // namespace shadelab::report
