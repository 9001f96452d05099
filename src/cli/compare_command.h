// `shadelab compare`: two backends' frames (or another renderer's, --image) diffed by the one
// rule (core/diff.h); exit 0 pass, 1 warn, 2 fail, 3 error.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addCompareCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
