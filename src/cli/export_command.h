// `shadelab export --blender FILE.py`: a Blender 3.4 script that builds the config's scene for
// Cycles (docs/blender.md) from the object `scene --json` prints, and the lab's map beside it.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addExportCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
