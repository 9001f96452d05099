// A sweep row (`shadelab bench`'s Measurement) as bench.json, advise's picks and bench.csv hold
// it: one table of its fields (key, member, what a valid value is) drives writing, reading with
// every check, and the CSV. Each key's meaning is the benchmarks' one vocabulary
// (report/bench_doc.h), which bench.json's "fields" and the report's tooltips read.
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "report/bench_doc.h"
#include "report/sweep.h"

namespace shadelab::report {

struct MeasurementField {
  using Member = std::variant<std::string Measurement::*, double Measurement::*, size_t Measurement::*, int Measurement::*,
                              bool Measurement::*>;
  std::string_view key;
  Member member;
  double lowest = 0;   // numbers: the smallest valid value (-1: a time that was not measured)
  double highest = 0;  // whole numbers: the largest (0: none)
  // After the value is read: throws Error "WHERE.key ..." for a value outside its set.
  void (*check)(const Measurement& m, const std::string& where) = nullptr;
};
// In bench.csv's column order.
std::span<const MeasurementField> measurementFields();

Json measurementJson(const Measurement& m);
// One row of bench.json (or advise's picks); `where` names it in errors ("FILE: rows[3]").
// Throws Error for a missing key, a value of the wrong type, a non-finite or out-of-range figure,
// a technique this shadelab does not have (or of another family), a verdict not PASS/WARN/FAIL/"".
Measurement measurementFrom(const Json& row, const std::string& where);
// bench.csv: a header of the keys, then a line a row (strings quoted, flags 1/0).
std::string measurementCsv(const std::vector<Measurement>& rows);

}  // namespace shadelab::report
