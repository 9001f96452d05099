#include "cli/convert_command.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/maps_command.h"
#include "core/error.h"
#include "core/image.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "mapping/maps.h"
#include "reflection/mirror_common.h"

namespace shadelab::cli {
namespace fs = std::filesystem;

namespace {

glm::vec3 parseDir(const std::string& s) {
  // Normalised in double: a float length of (1e20, 0, 0) overflows and the frame went NaN.
  return limits::direction("--view " + limits::echo(s), limits::parseVec3(s, "--view"));
}

int runConvert(const std::string& from, const std::string& fromMap, const std::string& to, int size,
               const std::string& out, const std::string& view) {
  const mapping::MapSpec& dst = mapping::findMap(to);
  if (size < 1 || size > limits::kMaxConvertSize)
    throw Error("--size " + std::to_string(size) + " is out of range [1, " + std::to_string(limits::kMaxConvertSize) + "]");
  limits::checkOutputSize("--size " + std::to_string(size) + " (" + dst.name + ")", (long long)dst.aspectW * size, (long long)dst.aspectH * size);
  if (fs::path(out).extension() != ".exr") throw Error("-o " + limits::echo(out) + ": convert writes linear HDR .exr files");
  if (fs::is_directory(out)) throw Error("-o " + out + ": is a folder; give a .exr file name");
  OutputSet set(fs::path(out).parent_path().string());
  set.checkTarget(fs::path(out).filename().string());  // before the work
  Image img = readImage(from);
  const mapping::MapSpec& src = inputMap(fromMap, img, from);
  const mapping::MapImage source = mapping::makeMapImage(src, std::move(img), from);
  const glm::mat3 frame = view.empty() ? glm::mat3(1.0f) : twin::viewFrame(parseDir(view));
  const Image result = mapping::resample(source, dst, dst.aspectW * size, dst.aspectH * size, frame);
  limits::checkFinite(result, out);
  writeExr(result, set.stage(fs::path(out).filename().string()));
  set.commit();
  std::printf("converted %s (%s, %dx%d) to %s (%s, %dx%d)\nwrote %s\n", from.c_str(), src.name.c_str(),
              source.texture().width(), source.texture().height(), dst.name.c_str(), dst.summary, result.width, result.height, out.c_str());
  return 0;
}

}  // namespace

void addConvertCommand(CLI::App& app, Subcommands& out) {
  struct Flags {
    std::string from, fromMap, to, out, view;
    int size = 256;
  };
  auto f = std::make_shared<Flags>();
  auto* convert = app.add_subcommand("convert", "resample an environment into another map, area-weighted, HDR kept");
  convert->add_option("--from", f->from, "input image")->required();
  convert->add_option("--from-map", f->fromMap, "input layout when its aspect does not tell: " + mapNames());
  convert->add_option("--to", f->to, "output map: " + mapNames())->required();
  convert->add_option("--size", f->size, "n: the output is aspectW*n x aspectH*n texels")->capture_default_str();
  convert->add_option("--view", f->view, "for a sphere map: the direction its camera looks (default -Z)");
  convert->add_option("-o,--output", f->out, "output .exr")->required();
  out.push_back({convert, [f] { return runConvert(f->from, f->fromMap, f->to, f->size, f->out, f->view); }});
}

}  // namespace shadelab::cli
