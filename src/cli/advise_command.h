// `shadelab advise`: the cheapest technique and parameters whose measured error is within a
// budget, from a bench.json or measured now (the sweep of report/sweep.h), or the cheapest
// area-light approximation from `bench area-lights`' rows.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addAdviseCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
