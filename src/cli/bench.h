// `shadelab bench` (the speed/accuracy sweep, CSV/JSON, charts and an HTML report) and
// `shadelab advise` (the cheapest technique whose measured error is within a budget).
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addBenchCommands(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
