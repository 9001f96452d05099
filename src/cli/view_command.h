// `shadelab view`: registers the classroom app's subcommand (the app itself is src/classroom/).
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addViewCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
