// `shadelab convert` (any map to any map) and `shadelab maps` (uniformity and accuracy tables).
#pragma once
#include <CLI/CLI.hpp>

namespace shadelab::cli {

// Adds both subcommands; the returned function runs whichever was chosen (0 if neither).
std::function<int()> addMapCommands(CLI::App& app);

}  // namespace shadelab::cli
