// `shadelab convert`: any environment map resampled into any other (mapping/maps.h), HDR kept.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addConvertCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
