// `shadelab bench peers`: another renderer (three.js, bench/peers/run.py) against the lab's reference.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

// Adds `peers` under `bench`.
void addBenchPeersCommand(CLI::App& bench, Subcommands& out);

}  // namespace shadelab::cli
