// `shadelab sh`: an environment's spherical-harmonic coefficients, spectrum, or a GLSL snippet.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addShCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
