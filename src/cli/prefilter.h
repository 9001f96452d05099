// `shadelab prefilter`: writes a glossy prefiltered chain (one EXR per level), with its error
// against brute force on request.
#pragma once
#include <CLI/CLI.hpp>

namespace shadelab::cli {

// Adds the subcommand; the returned function runs it when chosen (-1 otherwise).
std::function<int()> addPrefilterCommand(CLI::App& app);

}  // namespace shadelab::cli
