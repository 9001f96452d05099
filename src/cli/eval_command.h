// `shadelab eval`: a technique's CPU twin at given normals and view.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addEvalCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
