// The one printer of every benchmark's rows (a BenchDoc): the tables a person reads, the CSV a
// spreadsheet reads; the JSON is BenchDoc::toJson(). `shadelab bench <name>` writes all three from
// what the benchmark returns (cli/bench_command.cpp), so no benchmark formats a table of its own.
#pragma once
#include <string>

#include "report/bench_doc.h"

namespace shadelab::report {

// The notes, then each shown table (BenchDoc::show): its title, a heading of its column keys, a
// line a row in the order added; a key a row lacks is "-". Numbers right-aligned to 4 significant
// digits (whole numbers whole), strings left-aligned, flags yes/no.
std::string benchText(const BenchDoc& doc);
// Every row of every table: a header "table" and each key in the order first used, then a line a
// row; strings quoted, flags 1/0, a key the row lacks empty, a list or object as its JSON, quoted.
std::string benchCsv(const BenchDoc& doc);

}  // namespace shadelab::report
