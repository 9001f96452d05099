#include "cli/ltc_command.h"

#include <CLI/CLI.hpp>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>

#include "brdf/ltc_table.h"
#include "core/error.h"
#include "core/image_codec.h"
#include "core/output_set.h"

namespace shadelab::cli {
namespace {

struct FitFlags {
  int size = 64, samples = 32, maxEvaluations = 400;
  std::string out;
};

int runFit(const FitFlags& f) {
  if (f.size < 4 || f.size > 256) throw Error("--size " + std::to_string(f.size) + " is out of range [4, 256] (shipped: 32, 64)");
  if (f.samples < 4 || f.samples > 256) throw Error("--samples " + std::to_string(f.samples) + " is out of range [4, 256]");
  if (f.maxEvaluations < 10 || f.maxEvaluations > 100000)
    throw Error("--max-evaluations " + std::to_string(f.maxEvaluations) + " is out of range [10, 100000]");
  if (f.out.empty()) throw Error("-o was given an empty value");
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const ltc::Table t = ltc::fitTable({f.size, f.samples, f.maxEvaluations, {}});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  double maxRes = 0, sumSq = 0;
  int worstI = 0, worstJ = 0;
  long evaluations = 0;
  for (int j = 0; j < t.size; ++j)
    for (int i = 0; i < t.size; ++i) {
      const ltc::Texel& x = t.at(i, j);
      if (!std::isfinite(x.a + x.b + x.c + x.d + x.norm + x.fresnel + x.residual))
        throw Error("ltc fit: texel (" + std::to_string(i) + ", " + std::to_string(j) + ") is not finite");
      sumSq += x.residual * x.residual;
      evaluations += x.evaluations;
      if (x.residual > maxRes) maxRes = x.residual, worstI = i, worstJ = j;
    }
  const std::vector<float> rgb = ltc::packTable(t);
  OutputSet set(f.out);  // the tables and the residuals, all or none
  for (bool half : {false, true}) {
    const std::string name = ltc::tableFileName(f.size, half);
    codec::writePackedRgb(set.stage(name), f.out + "/" + name, 2 * f.size, f.size, rgb.data(), half);
  }
  const std::string csvName = "ggx-" + std::to_string(f.size) + "-residual.csv";
  {
    std::ofstream csv(set.stage(csvName));
    csv << "# shadelab ltc fit --size " << f.size << " --samples " << f.samples << " --max-evaluations " << f.maxEvaluations
        << "\n# residual: integral of |f - A D| over the integral of f (f = GGX f_s cos, F = 1); objective: the fit's "
           "integral of |f - A D|^3\ni,j,roughness,cos_theta,residual,objective,evaluations\n";
    char line[256];
    for (int j = 0; j < t.size; ++j)
      for (int i = 0; i < t.size; ++i) {
        const ltc::Texel& x = t.at(i, j);
        std::snprintf(line, sizeof line, "%d,%d,%.6f,%.6f,%.6e,%.6e,%d\n", i, j, ltc::texelRoughness(i, t.size),
                      ltc::texelCosTheta(j, t.size), x.residual, x.objective, x.evaluations);
        csv << line;
      }
    if (!csv) throw Error(f.out + "/" + csvName + ": cannot write");
  }
  set.commit();
  std::printf("ltc fit %dx%d (GGX, %d^2 samples per strategy, <= %d evaluations a texel): %.1f s wall, %.1f s CPU, %d threads, "
              "%ld evaluations\n",
              f.size, f.size, f.samples, f.maxEvaluations, wall, cpu, omp_get_max_threads(), evaluations);
  std::printf("fit residual (share of the lobe misplaced): max %.4f at roughness %.3f, cos theta %.3f; RMS %.4f\n", maxRes,
              ltc::texelRoughness(worstI, t.size), ltc::texelCosTheta(worstJ, t.size), std::sqrt(sumSq / double(t.texels.size())));
  std::printf("wrote %s/%s, %s, %s\n", f.out.c_str(), ltc::tableFileName(f.size, false).c_str(),
              ltc::tableFileName(f.size, true).c_str(), csvName.c_str());
  return 0;
}

}  // namespace

void addLtcCommand(CLI::App& app, Subcommands& out) {
  auto* c = app.add_subcommand("ltc", "linearly transformed cosines: fit the lab's GGX tables");
  c->require_subcommand(1);
  auto f = std::make_shared<FitFlags>();
  auto* fit = c->add_subcommand("fit", "fit GGX by LTC per (roughness, view) texel in double; writes ggx-<size>.slf (float), "
                                       ".slh (half) and ggx-<size>-residual.csv (each texel's fit residual)");
  fit->add_option("--size", f->size, "table side (the shipped tables: 32 and 64)")->capture_default_str();
  fit->add_option("--samples", f->samples, "the error's stratified grid per axis")->capture_default_str();
  fit->add_option("--max-evaluations", f->maxEvaluations, "Nelder-Mead evaluations per texel at most")->capture_default_str();
  fit->add_option("-o,--output", f->out, "output folder (the shipped tables: media/ltc)")->required();
  out.push_back({fit, [f] { return runFit(*f); }});
}

}  // namespace shadelab::cli
