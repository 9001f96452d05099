// `shadelab maps`: every map's sampling uniformity and, with --env, its lookup accuracy; and how
// convert and maps tell an input's layout.
#pragma once
#include <string>

#include "cli/subcommand.h"
#include "core/image.h"
#include "mapping/maps.h"

namespace shadelab::cli {

void addMapsCommand(CLI::App& app, Subcommands& out);

// The layout of an input: given, or told by its aspect where that is unambiguous. convert has
// --from-map for the rest (canSay); maps has none, and advises convert.
const mapping::MapSpec& inputMap(const std::string& given, const Image& img, const std::string& file, bool canSay = true);
// Every map's name, "equirect | cube | ...", as the flags list them.
std::string mapNames();

}  // namespace shadelab::cli
