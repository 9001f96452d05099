// Reading a bench.json back (`shadelab advise --results`): every row's shape and numbers are
// checked, so a file of the wrong shape is one error line naming it, never a library assertion.
#pragma once
#include <string>
#include <vector>

#include "report/sweep.h"

namespace shadelab::report {

// The rows measured on environment `envStem` in bench.json text; `name` is the file, for errors.
// Every row, of any environment, is read by the row table (report/measurement_row.h). Throws
// Error "NAME: ..." for a schema other than BenchDoc::kSchema (or none), a row's key missing or of
// the wrong type, a non-finite or negative figure, a technique this shadelab does not have (or of
// another family), or no rows for the environment.
std::vector<Measurement> parseBenchResults(const std::string& text, const std::string& name, const std::string& envStem);
// The same from a file, its size checked first (limits::kMaxResultsBytes).
std::vector<Measurement> readBenchResults(const std::string& path, const std::string& envStem);

}  // namespace shadelab::report
