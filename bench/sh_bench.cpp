// SH projection speed: time against order (1 .. 64) for the direct float sums, the direct double
// sums and the FFT azimuthal sums, on a 1024x512 and a 4096x2048 map, against streaming the
// same texels once (sh::streamSum: the same vector code, flags and OpenMP rows as the
// projection; in cache, and from memory after evicting the caches), all in one run.
// Run: build/shadelab-sh-bench [--runs 5] [--orders 1,2,3,...]. Medians; ratios from one run.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <time.h>

#include "core/error.h"
#include "scene/environment.h"
#include "sh/sh.h"

using namespace shadelab;
using Clock = std::chrono::steady_clock;

namespace {

void evictCaches() {
  static std::vector<char> junk(size_t(256) << 20);
  for (size_t i = 0; i < junk.size(); i += 64) junk[i] = char(junk[i] + 1);
}

// Wall time, or with --cpu-time the process's CPU time (on a machine shared with others,
// what the work costs rather than how long the scheduler made it wait; use with --threads 1).
bool gCpuTime = false;

double nowMs() {
  if (!gCpuTime) return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count();
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

double medianMs(int runs, const std::function<void()>& f, bool cold = false) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    if (cold) evictCaches();
    const double t0 = nowMs();
    f();
    ms.push_back(nowMs() - t0);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

Image upsample(const Image& src, int factor) {
  Image out(src.width * factor, src.height * factor);
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i) out.at(i, j) = src.at(i / factor, j / factor);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadelab SH projection benchmark"};
  int runs = 5;
  std::vector<int> orders = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
  std::string env = std::string(SHADELAB_SOURCE_DIR) + "/media/world/city.exr";
  app.add_option("--runs", runs, "runs per figure (median)")->capture_default_str();
  app.add_option("--orders", orders, "SH orders to time")->delimiter(',');
  int threads = 0;
  app.add_option("--threads", threads, "OpenMP threads (default: all)");
  app.add_flag("--cpu-time", gCpuTime, "time by process CPU time instead of wall time");
  app.add_option("--env", env, "a 1024x512 map (the 4096x2048 one is it, upsampled 4x)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) omp_set_num_threads(threads);
  try {
    const Image small = loadEnvironment(env, 0, 0).map.levels[0];
    const Image big = upsample(small, 4096 / small.width);
    volatile double sink = 0;
    std::printf("SH projection, %d OpenMP threads, medians of %d, %s (machine shared; ratios from this run)\n",
                omp_get_max_threads(), runs, gCpuTime ? "process CPU time" : "wall time");
    std::printf("Auto = direct float below order %d, FFT from there (sh::fftCrossoverOrder)\n",
                sh::fftCrossoverOrder(small.width));
    for (const Image* img : {&small, &big}) {
      const double warm = medianMs(runs, [&] { sink = sink + sh::streamSum(*img); });
      const double cold = medianMs(runs, [&] { sink = sink + sh::streamSum(*img); }, true);
      const double sh9 = medianMs(runs, [&] { sink = sink + sh::project(*img, 3)[0].x; });
      const double sh9Cold = medianMs(runs, [&] { sink = sink + sh::project(*img, 3)[0].x; }, true);
      std::printf("\n%dx%d (%.0f MB): stream texels once %.2f ms warm (just read: in cache as far as it fits), %.2f ms cold (caches evicted)\n", img->width,
                  img->height, img->pixels.size() * 12.0 / 1e6, warm, cold);
      std::printf("  SH9 (order 3): %.2f ms warm (%.2fx stream), %.2f ms cold (%.2fx stream; goal <= 2x)\n",
                  sh9, sh9 / warm, sh9Cold, sh9Cold / cold);
      std::printf("  %5s | %10s %10s %10s | %10s %10s\n", "order", "direct f32", "direct f64", "FFT f64", "auto", "auto/stream");
      for (int order : orders) {
        const int r = img == &big && order > 16 ? std::max(1, runs / 2) : runs;
        const double d = medianMs(r, [&] { sink = sink + sh::project(*img, order, glm::mat3(1.0f), sh::Azimuthal::Direct)[0].x; });
        const double dd = order <= 8 || (img == &small && order <= 32)
                              ? medianMs(std::max(1, r / 2), [&] { sink = sink + sh::project(*img, order, glm::mat3(1.0f), sh::Azimuthal::DirectDouble)[0].x; })
                              : -1;
        // The FFT's cost hardly depends on the order: timed from order 8 on the large map.
        const double f = img == &big && order < 8 ? -1 : medianMs(r, [&] { sink = sink + sh::project(*img, order, glm::mat3(1.0f), sh::Azimuthal::Fft)[0].x; });
        const double a = order >= sh::fftCrossoverOrder(img->width) ? f : d;
        auto cell = [](double v) {
          char b[32];
          std::snprintf(b, sizeof b, v < 0 ? "-" : "%.2f", v);
          return std::string(b);
        };
        std::printf("  %5d | %10.2f %10s %10s | %10.2f %10.2fx\n", order, d, cell(dd).c_str(), cell(f).c_str(), a, a / warm);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
