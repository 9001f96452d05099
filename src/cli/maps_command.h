// `shadelab convert` (any map to any map) and `shadelab maps` (uniformity and accuracy tables).
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

// Adds both subcommands; the returned function runs whichever was chosen (0 if neither).
void addMapCommands(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
