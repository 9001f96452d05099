// `shadelab scene --json`: the config's scene written down (schema "shadelab-scene/1",
// docs/scene.md), everything another renderer needs to render the same image.
#pragma once
#include <nlohmann/json.hpp>

#include "cli/subcommand.h"
#include "config/config.h"
#include "technique/technique.h"

namespace shadelab::cli {

void addSceneCommand(CLI::App& app, Subcommands& out);
// The scene `scene --json` prints, for config c rendered with technique t; `export --blender`
// builds its script from this same object.
nlohmann::ordered_json sceneJson(const LabConfig& c, const Technique& t);

}  // namespace shadelab::cli
