// `shadelab list`: the technique registry, the light kinds, the stated limits, the exit codes and
// the config's own keys, as text, JSON or the Markdown of docs/.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addListCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
