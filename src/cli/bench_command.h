// `shadelab bench` (the speed/accuracy sweep, CSV/JSON, charts and an HTML report) and its
// benchmarks, `bench <name>` (report/benchmarks.h); it adds `advise` (cli/advise_command.h) after `bench`.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addBenchCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
