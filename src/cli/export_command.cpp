#include "cli/export_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include "cli/scene_command.h"
#include "cli/scene_flags.h"
#include "core/image.h"
#include "core/output_set.h"
#include "core/paths.h"
#include "scene/band_limit.h"
#include "technique/registry.h"

namespace shadelab::cli {
namespace {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

// What the script builds exactly or with a stated difference (docs/blender.md); anything else is
// refused here, before a file is written, rather than rendered as something else.
void checkExportable(const json& s, const std::string& technique) {
  const std::string object = s["object"]["kind"];
  if (object != "sphere" && object != "plane")
    throw Error("export --blender: the " + object + " has no exact Cycles primitive (spheres are exact point clouds, "
                "the plane a quad); use --object sphere or plane");
  const std::string model = s["material"]["model"];
  static const std::set<std::string> models = {"lambert", "lambert + ggx", "ggx", "mirror"};
  if (!models.count(model))
    throw Error("export --blender: technique " + technique + "'s material (" + model +
                ") has no Cycles counterpart (exported: lambert, ggx, lambert + ggx, mirror)");
  static const std::set<std::string> kinds = {"point", "directional", "sphere", "disc", "rect"};
  int i = 0;
  for (const json& L : s["lights"]) {
    const std::string kind = L["kind"];
    if (L["shaded_by_technique"].get<bool>() && !kinds.count(kind))
      throw Error("export --blender: light " + std::to_string(i) + " (" + kind +
                  ") has no Cycles counterpart (exported: point, directional, sphere, disc, rect)");
    ++i;
  }
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the Blender scene builder");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int runExport(const SceneFlags& f, const std::string& file) {
  const LabConfig c = f.load();
  if (c.technique == "all") throw Error("export takes one technique (--technique NAME): the material is the technique's");
  const fs::path script(file);
  if (script.extension() != ".py") throw Error("--blender " + file + ": the script's name must end in .py");
  const fs::path dir = script.has_parent_path() ? script.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw Error("--blender " + file + ": folder " + dir.string() + " does not exist");
  const json scene = sceneJson(c, findTechnique(c.technique));
  checkExportable(scene, c.technique);
  const std::string builder = readText(shadelab::dataDir() + "/bench/peers/blender_scene.py");

  // The map as the lab holds it (rotation aside): exposed, sanitised, band-limited when sh_order > 0.
  // Both files staged and moved into place together: never one without the other, nor half of one.
  OutputSet set(dir.string());
  const fs::path map = dir / (script.stem().string() + ".env.exr");
  writeExr(loadEnvironment(c.environment).map.levels[0], set.stage(map.filename().string()));
  const std::string staged = set.stage(script.filename().string());
  std::ofstream out(staged, std::ios::binary);
  out << "# Written by `shadelab export --blender` from the scene `shadelab scene --json` prints (shadelab-scene/1).\n"
      << "import json\n\n"
      << "SCENE = json.loads(r\"\"\"" << scene.dump(1) << "\"\"\")\n"
      << "ENV_MAP = " << json(map.filename().string()).dump() << "  # beside this file\n\n"
      << builder;
  out.close();
  if (!out) throw Error("--blender " + file + ": cannot write it");
  set.commit();
  std::cout << script.string() << "\n" << map.string() << "\n";
  return 0;
}

}  // namespace

void addExportCommand(CLI::App& app, Subcommands& out) {
  auto* c = app.add_subcommand("export", "the config's scene for another renderer: --blender FILE.py, a Blender 3.4 "
                                         "script that builds it for Cycles (docs/blender.md)");
  auto f = std::make_shared<SceneFlags>();
  auto file = std::make_shared<std::string>();
  f->add(c, false);
  c->add_option("--blender", *file, "the Blender script to write (FILE.py; the map is written beside it as FILE.env.exr)")
      ->required();
  out.push_back({c, [f, file] { return runExport(*f, *file); }});
}

}  // namespace shadelab::cli
