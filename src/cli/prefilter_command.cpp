#include "core/progress.h"
#include "cli/prefilter_command.h"

#include <CLI/CLI.hpp>

#include <memory>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "core/error.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "glossy/prefilter.h"
#include "mapping/maps.h"
#include "scene/environment.h"
#include "core/conventions.h"

namespace shadelab::cli {
namespace fs = std::filesystem;

namespace {

struct Flags {
  std::string env, map = "cube", lobe = "phong", out;
  int size = 256, levels = 8, check = 0;
  double topExponent = 1, maxError = 0;
  bool noSeamFix = false, brute = false;
};

// Level k as a face list (6n x n, faces +X -X +Y -Y +Z -Z), the layout `convert` reads.
Image faceList(const CubeTexture& c, int k) {
  const int n = c.faces[0].levels[k].width;
  Image img(6 * n, n);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) img.at(f * n + x, y) = c.faces[f].levels[k].at(x, y);
  return img;
}

int runPrefilter(const Flags& f) {
  if (f.map != "cube") throw Error("--map " + f.map + ": prefilter writes cube chains only (lat-long and paraboloid are not done yet)");
  if (f.size < 2 || f.size > limits::kMaxPrefilterSize || (f.size & (f.size - 1)))
    throw Error("--size " + std::to_string(f.size) + ": a power of two in [2, " + std::to_string(limits::kMaxPrefilterSize) + "]");
  // The registry's range for top_exponent; a NaN passed "> 0" before.
  limits::number("--top-exponent", f.topExponent, limits::kMinTopExponent, limits::kMaxTopExponent);
  // Checked before any work: 34 levels wrote four files, then failed.
  if (const std::string why = glossy::chainLevelsProblem(f.levels, f.size); !why.empty())
    throw Error("--levels " + std::to_string(f.levels) + " with --size " + std::to_string(f.size) + ": " + why);
  if (f.check < 0 || f.check > limits::kMaxPrefilterCheck)
    throw Error("--check " + std::to_string(f.check) + " is out of range [0, " + std::to_string(limits::kMaxPrefilterCheck) + "]");
  if (f.out.empty()) throw Error("-o was given an empty value");
  glossy::ChainSpec s{f.size, f.levels, glossy::parseLobe(f.lobe), f.topExponent, !f.noSeamFix};
  glossy::checkSpec(s);
  // Memory: the decoded source, its cube and the chain are what must be held; the environment
  // (and its texel list, 56 bytes a texel) is kept only for --brute and --check.
  if (f.maxError < 0 || (f.maxError > 0 && f.brute)) throw Error("--max-error: a relative RMSE > 0, for the fast path (not with --brute)");
  const bool needSource = f.brute || f.check > 0 || f.maxError > 0;
  const std::string stem = fs::path(f.env).stem().string();
  auto levelName = [&](int k) { return stem + "-" + f.lobe + "-level" + std::to_string(k) + ".exr"; };
  OutputSet set(f.out);  // every level or none; each target checked before the work
  for (int k = 0; k < f.levels; ++k) set.checkTarget(levelName(k));
  std::optional<Environment> env = loadEnvironment(f.env, 0.0f, 0.0f);
  const int envW = env->map.width(), envH = env->map.height();
  ProgressLine progress("prefilter", size_t(f.levels) + 2 + (f.check > 0));  // resample, prefilter, each level, the check
  const auto t0 = std::chrono::steady_clock::now();
  CubeTexture box;
  {
    const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"),
                                                  needSource ? env->map.levels[0] : std::move(env->map.levels[0]), f.env);
    if (!needSource) env.reset();
    box = CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * f.size, f.size), false);
  }
  const auto t1 = std::chrono::steady_clock::now();
  progress.spend("resample", std::chrono::duration<double>(t1 - t0).count());
  progress.step("resample");
  std::optional<glossy::Source> full;
  if (needSource) full = glossy::equirectSource(env->map.levels[0]);
  std::optional<glossy::TunedChain> tuned;
  if (f.maxError > 0) tuned = glossy::prefilterToError(box, *full, s, f.maxError, f.check > 0 ? f.check : 400);
  const CubeTexture chain = tuned ? std::move(tuned->chain) : f.brute ? glossy::prefilterBrute(box, *full, s) : glossy::prefilterFast(box, s);
  const auto t2 = std::chrono::steady_clock::now();
  progress.spend("prefilter", std::chrono::duration<double>(t2 - t1).count());
  progress.step("prefilter");
  if (tuned) std::fputs(glossy::levelChoiceTable(*tuned, f.maxError).c_str(), stdout);
  std::printf("%s chain of %s: %d levels from %d, %s lobes, seam fix %s; resample %.3f s, prefilter (%s) %.3f s\n",
              f.map.c_str(), f.env.c_str(), f.levels, f.size, f.lobe.c_str(), s.seamFix ? "on" : "off",
              std::chrono::duration<double>(t1 - t0).count(), f.brute ? "brute force" : "fast",
              std::chrono::duration<double>(t2 - t1).count());
  for (int k = 0; k < f.levels; ++k) {
    const std::string name = levelName(k);
    const std::string path = (fs::path(f.out) / name).string();
    const Image level = faceList(chain, k);
    limits::checkFinite(level, path);
    {
      auto t = progress.time("writing");
      writeExr(level, set.stage(name));
    }
    progress.step("level " + std::to_string(k));
    if (k == 0)
      std::printf("level 0: %4d^2, the source (mirror)                 wrote %s\n", f.size, path.c_str());
    else
      std::printf("level %d: %4d^2, exponent %9.2f, sigma %6.2f deg  wrote %s\n", k, f.size >> k,
                  glossy::levelExponent(s, k), 180.0 / conv::kPiD / std::sqrt(glossy::levelExponent(s, k)), path.c_str());
  }
  set.commit();
  if (f.check > 0) {
    std::printf("against brute force over the %dx%d source, %d texels per level:\n", envW, envH, f.check);
    const auto errors = [&] {
      auto t = progress.time("check");
      return glossy::compareWithBrute(chain, *full, s, f.check);
    }();
    for (const glossy::LevelError& e : errors)
      std::printf("level %d: rel RMSE %.5f  p99 rel %.4f  max rel %.4f  (%d texels)\n", e.level, e.relRmse, e.p99Rel, e.maxRel, e.samples);
    progress.step("check");
  }
  progress.finish();
  return 0;
}

}  // namespace

void addPrefilterCommand(CLI::App& app, Subcommands& out) {
  auto f = std::make_shared<Flags>();
  auto* c = app.add_subcommand("prefilter", "write a glossy prefiltered cube chain, one EXR face list (6n x n) per level");
  c->add_option("--env,-e", f->env, "equirectangular environment (2:1)")->required();
  c->add_option("--map", f->map, "chain layout: cube")->capture_default_str();
  c->add_option("--size", f->size, "face side of level 0 (a power of two)")->capture_default_str();
  c->add_option("--levels", f->levels, "levels; level k is size/2^k with exponent e_top 4^(levels-1-k)")->capture_default_str();
  c->add_option("--lobe", f->lobe, "gauss | phong")->capture_default_str();
  c->add_option("--top-exponent", f->topExponent, "exponent of the last level")->capture_default_str();
  c->add_flag("--no-seam-fix", f->noSeamFix, "filter each face alone (shows the seams)");
  c->add_flag("--brute", f->brute, "brute force over the full-resolution source instead of the fast path (slow)");
  c->add_option("--check", f->check, "measure N texels per level against brute force")->capture_default_str();
  c->add_option("--max-error", f->maxError, "per level, the cheapest fast-path setting whose rel RMSE against brute force "
                                            "(on --check texels, default 400) is within this, e.g. 0.005");
  c->add_option("-o,--output", f->out, "output folder; files <env>-<lobe>-level<k>.exr")->required();
  out.push_back({c, [f] { return runPrefilter(*f); }});
}

}  // namespace shadelab::cli
