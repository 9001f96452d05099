// `shadelab ltc fit`: the lab's GGX tables of linearly transformed cosines (brdf/ltc_table.h), in float
// and half, with each texel's fit residual.
#pragma once
#include "cli/subcommand.h"

namespace shadelab::cli {

void addLtcCommand(CLI::App& app, Subcommands& out);

}  // namespace shadelab::cli
