// Glossy prefilter benchmark: a 256^2 cube, 8 levels, Phong lobes (and Gauss): the fast path's
// time (median of runs) and its error against brute force over the full-resolution source
// (relative RMSE at sampled texel centres of levels 1..7); brute force's time for the whole chain
// is extrapolated from its measured time per texel on those samples (the whole chain would take
// minutes). Goal (issue 6): fast path under 1 s at under 1% relative RMSE. Then per level every
// fast-path setting's time against its brute-force error (the table `prefilter --max-error` prints).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "glossy/prefilter.h"
#include "mapping/maps.h"
#include "scene/environment.h"

using namespace shadelab;

constexpr double kMaxError = 0.005;  // the budget the table marks its choice for (README's example)

int main(int argc, char** argv) {
  std::string envPath = std::string(SHADELAB_SOURCE_DIR) + "/media/world/city.exr", jsonPath;
  int samples = 200, runs = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--env") envPath = argv[i + 1];
    else if (a == "--json") jsonPath = argv[i + 1];
    else if (a == "--samples") samples = std::stoi(argv[i + 1]);
    else if (a == "--runs") runs = std::stoi(argv[i + 1]);
    else { std::fprintf(stderr, "usage: shadelab-glossy-bench [--env F] [--samples N] [--runs N] [--json OUT]\n"); return 1; }
  }
  const Environment env = loadEnvironment(envPath, 0, 0);
  const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), env.map.levels[0], envPath);
  const CubeTexture box = CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * 256, 256), true);
  const glossy::Source full = glossy::equirectSource(env.map.levels[0]);
  std::printf("%s (%dx%d), 256^2 cube, 8 levels, %d threads, brute force sampled at %d texels per level\n", envPath.c_str(),
              env.map.width(), env.map.height(), omp_get_max_threads(), samples);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (glossy::Lobe lobe : {glossy::Lobe::Phong, glossy::Lobe::Gauss}) {
    const glossy::ChainSpec s{256, 8, lobe, 1.0, true};
    std::vector<double> times, cpu;
    CubeTexture chain;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      chain = glossy::prefilterFast(box, s);
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    const std::vector<glossy::LevelError> errs = glossy::compareWithBrute(chain, full, s, samples);
    double bruteTotal = 0, se = 0;
    for (const glossy::LevelError& e : errs) {
      bruteTotal += 6.0 * (256 >> e.level) * (256 >> e.level) * e.bruteSecondsPerTexel;
      se += e.relRmse * e.relRmse;  // a summary of the levels' figures (core/diff.h), not another error measure
    }
    const double meanRel = std::sqrt(se / std::max<size_t>(errs.size(), 1));
    // The same against brute force over the 256^2 base cube itself: the filter's own error,
    // without the resampling of the source into the cube.
    const glossy::Source base = glossy::cubeSource(box, 0);
    for (const glossy::LevelError& e : glossy::compareWithBrute(chain, base, s, samples / 4))
      std::printf("  (vs brute force over the base cube) level %d rel RMSE %.5f\n", e.level, e.relRmse);
    std::printf("\n%s lobes: fast prefilter %.3f s wall (median of %d; %.3f s CPU over all threads), brute force ~%.0f s wall (extrapolated), ratio %.0fx\n",
                glossy::lobeName(lobe), times[times.size() / 2], runs, cpu[cpu.size() / 2], bruteTotal, bruteTotal / times[times.size() / 2]);
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (const glossy::LevelError& e : errs) {
      std::printf("  level %d  %3d^2  e %8.1f  rel RMSE %.5f  p99 rel %.4f  max rel %.4f\n", e.level, 256 >> e.level, e.exponent,
                  e.relRmse, e.p99Rel, e.maxRel);
      levels.push_back({{"level", e.level}, {"exponent", e.exponent}, {"rel_rmse", e.relRmse}, {"p99_rel", e.p99Rel}, {"max_rel", e.maxRel}});
    }
    std::printf("  rms over levels of the rel RMSE: %.5f\n", meanRel);
    // Time against brute-force error per level: every fast-path setting (glossy/prefilter.h).
    const glossy::TunedChain tuned = glossy::prefilterToError(box, full, s, kMaxError, samples);
    std::fputs(glossy::levelChoiceTable(tuned, kMaxError).c_str(), stdout);
    // Seams: border texels against brute force, with the cross-face filtering and without it.
    glossy::ChainSpec perFace = s;
    perFace.seamFix = false;
    const CubeTexture noFix = glossy::prefilterFast(box, perFace);
    const auto edgeFix = glossy::compareWithBrute(chain, full, s, samples / 2, 7, true);
    const auto edgeNoFix = glossy::compareWithBrute(noFix, full, s, samples / 2, 7, true);
    nlohmann::ordered_json seams = nlohmann::ordered_json::array();
    for (size_t q = 0; q < edgeFix.size(); ++q) {
      std::printf("  face-edge texels, level %d: rel RMSE %.5f with the cross-face filter, %.5f per face\n", edgeFix[q].level,
                  edgeFix[q].relRmse, edgeNoFix[q].relRmse);
      seams.push_back({{"level", edgeFix[q].level}, {"rel_rmse_fix", edgeFix[q].relRmse}, {"rel_rmse_per_face", edgeNoFix[q].relRmse}});
    }
    out.push_back({{"lobe", glossy::lobeName(lobe)}, {"face_edges", seams}, {"fast_seconds_median", times[times.size() / 2]}, {"fast_cpu_seconds_median", cpu[cpu.size() / 2]},
                   {"brute_seconds_extrapolated", bruteTotal}, {"rel_rmse_levels_rms", meanRel}, {"levels", levels}});
  }
  if (!jsonPath.empty()) std::ofstream(jsonPath) << out.dump(2) << "\n";
  return 0;
}
