// `shadelab scene --json`: the config's scene written down (schema "shadelab-scene/1",
// docs/scene.md), everything another renderer needs to render the same image.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addSceneCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
