// `shadelab render`: a config's frames, one technique or all, as display PNG and linear EXR.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addRenderCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
