#include "cli/maps_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "core/conventions.h"
#include "core/diff.h"
#include "core/error.h"
#include "core/limits.h"

namespace shadelab::cli {
using json = nlohmann::ordered_json;

const mapping::MapSpec& inputMap(const std::string& given, const Image& img, const std::string& file, bool canSay) {
  const std::string say = canSay ? "say which with --from-map"
                                 : "convert it first (shadelab convert --from FILE --from-map NAME --to equirect -o FILE.exr)";
  if (!given.empty()) {
    const mapping::MapSpec& m = mapping::findMap(given);
    mapping::checkSize(m, img.width, img.height, file);
    return m;
  }
  if (img.width == 2 * img.height) return mapping::findMap("equirect");
  if (img.width == 6 * img.height) return mapping::findMap("cube");
  if (img.width * 3 == img.height * 4) return mapping::findMap("cube-cross");
  if (img.width == img.height)
    throw Error(file + ": a square image could be a spheremap, angular, octahedral or octahedral-ea map: " + say);
  throw Error(file + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
              " fits no map layout (2:1 equirect, 6:1 cube faces, 4:3 cube cross" + (canSay ? ", 1:1 with --from-map)" : ")"));
}

std::string mapNames() {
  std::string names;
  for (const mapping::MapSpec& m : mapping::allMaps()) names += (names.empty() ? "" : " | ") + m.name;
  return names;
}

namespace {

// Directions spread evenly over the sphere (Fibonacci lattice).
std::vector<glm::vec3> fibonacci(int n) {
  std::vector<glm::vec3> d(n);
  const double golden = conv::kPiD * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y), phi = golden * i;
    d[i] = glm::vec3(float(r * std::cos(phi)), float(y), float(r * std::sin(phi)));
  }
  return d;
}

// Map lookup against the source's own lookup over uniform directions (both bilinear, level 0),
// the figures of core/diff.h.
DiffStats lookupAccuracy(const mapping::MapImage& src, const mapping::MapImage& map, const std::vector<glm::vec3>& dirs) {
  std::vector<glm::dvec3> a(dirs.size()), b(dirs.size());
#pragma omp parallel for
  for (size_t i = 0; i < dirs.size(); ++i) a[i] = glm::dvec3(map.lookup(dirs[i])), b[i] = glm::dvec3(src.lookup(dirs[i]));
  return diffValues(a, b);
}

int runMaps(int size, bool asJson, const std::string& env) {
  // 0 gave NaN figures and 100000 ran out of memory.
  if (size < 1 || size > limits::kMaxMapsTableSize)
    throw Error("--size " + std::to_string(size) + " is out of range [1, " + std::to_string(limits::kMaxMapsTableSize) + "]");
  json rows = json::array();
  std::unique_ptr<mapping::MapImage> source;
  std::vector<glm::vec3> dirs;
  if (!env.empty()) {
    Image img = readImage(env);
    source = std::make_unique<mapping::MapImage>(mapping::makeMapImage(inputMap("", img, env, false), std::move(img), env));
    dirs = fibonacci(200000);
  }
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    const int w = m.aspectW * size, h = m.aspectH * size;
    const mapping::Uniformity u = mapping::uniformity(m, w, h);
    json r = {{"map", m.name}, {"summary", m.summary}, {"citation", m.citation}, {"width", w}, {"height", h},
              {"solid_angle_min", u.minSolidAngle}, {"solid_angle_max", u.maxSolidAngle}, {"max_over_min", u.ratio},
              {"used_fraction", u.usedFraction}, {"total_solid_angle", u.totalSolidAngle},
              {"solid_angle_formula", m.texelSolidAngle ? "analytic" : "quadrature"}, {"weak_at", m.weakness}};
    if (m.name == "cube" || m.name == "cube-cross") {
      // Texels at this size, and the limit for fine texels: the density ratio (1 + 1 + 1)^(3/2).
      r["centre_over_corner"] = mapping::cubeTexelSolidAngle(size / 2, size / 2, size) / mapping::cubeTexelSolidAngle(0, 0, size);
      r["centre_over_corner_limit"] = mapping::cubeTexelSolidAngleAt({0, 0, 1}, 1.0f) / mapping::cubeTexelSolidAngleAt({1, 1, 1}, 1.0f);
    }
    if (source) {
      // Equal memory: every map gets about the texels of a size x size x 6 cube.
      json acc = json::array();
      for (int texels : {6 * 32 * 32, 6 * 64 * 64, 6 * 128 * 128, 6 * 256 * 256}) {
        const int n = std::max(1, int(std::lround(std::sqrt(double(texels) / (m.aspectW * m.aspectH)))));
        const mapping::MapImage mi = mapping::makeMapImage(m, mapping::resample(*source, m, m.aspectW * n, m.aspectH * n), m.name);
        const DiffStats a = lookupAccuracy(*source, mi, dirs);
        acc.push_back({{"texels", m.aspectW * m.aspectH * n * n}, {"bytes_rgba32f", 16 * m.aspectW * m.aspectH * n * n},
                       {"rel_rmse", a.relRmse}, {"max_rel", a.maxRel}, {"p99_rel", a.p99Rel},
                       {"max_abs_over_peak", a.maxAbsOverPeak}});
      }
      r["lookup_error_vs_source"] = acc;
    }
    rows.push_back(r);
  }
  if (asJson) {
    std::cout << rows.dump(2) << "\n";
    return 0;
  }
  std::printf("%-14s %11s %9s %8s %12s  %s\n", "map", "size", "max/min", "used", "sum (4pi=1)", "weak at");
  for (const json& r : rows)
    std::printf("%-14s %5dx%-5d %9.4g %7.1f%% %12.6f  %s\n", r["map"].get<std::string>().c_str(), int(r["width"]),
                int(r["height"]), double(r["max_over_min"]), 100 * double(r["used_fraction"]),
                double(r["total_solid_angle"]) / (4 * conv::kPiD), r["weak_at"].get<std::string>().c_str());
  if (source) {
    std::printf("\nlookup error against the source over 200000 uniform directions (bilinear, level 0):\n");
    for (const json& r : rows)
      for (const json& a : r["lookup_error_vs_source"])
        std::printf("%-14s %8d texels  rel RMSE %.4f  p99 %.4f  max %.3f\n", r["map"].get<std::string>().c_str(),
                    int(a["texels"]), double(a["rel_rmse"]), double(a["p99_rel"]), double(a["max_rel"]));
  }
  return 0;
}

}  // namespace

void addMapsCommand(CLI::App& app, Subcommands& out) {
  struct Flags {
    std::string env;
    int tableSize = 128;
    bool json = false;
  };
  auto f = std::make_shared<Flags>();
  auto* table = app.add_subcommand("maps", "every map's sampling uniformity; with --env, lookup accuracy at equal memory");
  table->add_option("--size", f->tableSize, "n for the table (aspectW*n x aspectH*n)")->capture_default_str();
  table->add_option("--env", f->env, "measure lookup error against this environment");
  table->add_flag("--json", f->json, "print JSON");
  out.push_back({table, [f] { return runMaps(f->tableSize, f->json, f->env); }});
}

}  // namespace shadelab::cli
