// `shadelab prefilter`: writes a glossy prefiltered chain (one EXR per level), with its error
// against brute force on request.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

// Adds the subcommand; the returned function runs it when chosen (-1 otherwise).
void addPrefilterCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
