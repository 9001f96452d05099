#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/progress.h"
#include "core/timing.h"
#include "core/error.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "scene/environment.h"
#include "sh/rotation.h"
#include "sh/sh.h"
#include "sh/project.h"

namespace shadelab::report {

namespace {

Image upsample(const Image& src, int factor) {
  Image out(src.width * factor, src.height * factor);
  for (int j = 0; j < out.height; ++j)
    for (int i = 0; i < out.width; ++i) out.at(i, j) = src.at(i / factor, j / factor);
  return out;
}

}  // namespace

BenchDoc runShBench(const ShBenchOptions& o) {
  if (o.runs < 1) throw Error("--runs must be >= 1");
  for (int order : o.orders)
    if (order < 1 || order > 64) throw Error("--orders: " + std::to_string(order) + " is out of range [1, 64]");
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const Image small = loadEnvironment(o.env, 0, 0).map.levels[0];
  if (small.width > 4096) throw Error(o.env + ": wider than 4096 texels; the benchmark upsamples it to 4096");
  const Image big = upsample(small, std::max(1, 4096 / small.width));
  BenchDoc doc("sh", "how SH projection time grows with the order, for each way of summing, against streaming the texels once");
  doc.settings() = {{"runs", o.runs}, {"orders", o.orders}, {"threads", omp_get_max_threads()},
                    {"time", o.cpuTime ? "process CPU time" : "wall"}, {"env", o.env}};
  const TimingMode warmMode{.cpuTime = o.cpuTime}, coldMode{.cold = true, .cpuTime = o.cpuTime};
  const char* timeKey = o.cpuTime ? "process_cpu_ms" : "ms";
  volatile double sink = 0;
  doc.notef("SH projection, %d OpenMP threads, medians of %d, %s (machine shared; ratios from this run)", omp_get_max_threads(),
            o.runs, o.cpuTime ? "process CPU time" : "wall time");
  doc.notef("auto = direct float below order %d, FFT from there (sh::fftCrossoverOrder); cache warm: just read (in cache as far "
            "as it fits), cold: the caches evicted first", sh::fftCrossoverOrder(small.width));
  doc.show("projection", "SH projection against streaming the same texels once (over_stream; the goal for SH9 cold: <= 2)",
           {"width", "height", "method", "cache", "order", timeKey, "over_stream"});
  doc.show("rotation", "SH rotation (turning the coefficients) against projecting the turned map again",
           {"width", "height", "method", "order", timeKey});
  ProgressLine progress("bench sh", 3 * o.orders.size());
  for (const Image* img : {&small, &big}) {
    auto row = [&](const std::string& method, int order, const char* cache, double ms, double over) {
      Json r = {{"width", img->width}, {"height", img->height}, {"method", method}, {"cache", cache}, {timeKey, ms}};
      if (order > 0) r["order"] = order;
      r["over_stream"] = over;
      doc.add("projection", r);
    };
    const double warm = medianMs(o.runs, [&] { sink = sink + sh::streamSum(*img); }, warmMode);
    const double cold = medianMs(o.runs, [&] { sink = sink + sh::streamSum(*img); }, coldMode);
    const double sh9 = medianMs(o.runs, [&] { sink = sink + sh::project(*img, 3)[0].x; }, warmMode);
    const double sh9Cold = medianMs(o.runs, [&] { sink = sink + sh::project(*img, 3)[0].x; }, coldMode);
    row("stream texels once (sh::streamSum)", 0, "warm", warm, 1);
    row("stream texels once (sh::streamSum)", 0, "cold", cold, 1);
    row("auto", 3, "warm", sh9, sh9 / warm);
    row("auto", 3, "cold", sh9Cold, sh9Cold / cold);
    for (int order : o.orders) {
      const int r = img == &big && order > 16 ? std::max(1, o.runs / 2) : o.runs;
      auto time = [&](sh::Azimuthal a, int runs) {
        return medianMs(runs, [&] { sink = sink + sh::project(*img, order, glm::mat3(1.0f), a)[0].x; }, warmMode);
      };
      const double d = time(sh::Azimuthal::Direct, r);
      const bool doubles = order <= 8 || (img == &small && order <= 32);
      const double dd = doubles ? time(sh::Azimuthal::DirectDouble, std::max(1, r / 2)) : -1;
      // The FFT's cost hardly depends on the order: timed from order 8 on the large map.
      const double f = img == &big && order < 8 ? -1 : time(sh::Azimuthal::Fft, r);
      row("direct f32", order, "warm", d, d / warm);
      if (dd >= 0) row("direct f64", order, "warm", dd, dd / warm);
      if (f >= 0) row("fft f64", order, "warm", f, f / warm);
      progress.step("projection " + std::to_string(img->width) + " wide, order " + std::to_string(order));
    }
  }
  // Rotation: turning the coefficients by sh::Rotation against projecting the turned map again,
  // by the separable sums (a turn about +Y, the lab's only one before) and per texel (any axis).
  const glm::dmat3 turn = sh::axisAngle({0.3, -0.8, 0.5}, 1.234);
  const glm::mat3 turnY(sh::axisAngle({0, 1, 0}, 1.234));
  for (int order : o.orders) {
    auto row = [&](const std::string& method, double ms) {
      doc.add("rotation", {{"width", small.width}, {"height", small.height}, {"method", method}, {"order", order}, {timeKey, ms}});
    };
    const sh::Coeffs c = sh::project(small, order);
    const double build = medianMs(o.runs, [&] { sink = sink + sh::Rotation(turn, order).at(0, 0, 0); }, warmMode);
    const sh::Rotation rot(turn, order);
    const double apply = medianMs(o.runs, [&] { sink = sink + rot.apply(c)[0].x; }, warmMode);
    const double both = medianMs(o.runs, [&] { sink = sink + sh::Rotation(turn, order).apply(c)[0].x; }, warmMode);
    const double reY = medianMs(o.runs, [&] { sink = sink + sh::project(small, order, turnY)[0].x; }, warmMode);
    const double reAny = medianMs(order > 16 ? 1 : std::max(1, o.runs / 2), [&] { sink = sink + sh::projectRotated(small, order, turn)[0].x; }, warmMode);
    row("sh::Rotation: build the matrices (Ivanic & Ruedenberg)", build);
    row("sh::Rotation::apply: turn RGB coefficients", apply);
    row("sh::Rotation: build and apply", both);
    row("reproject the map turned about +Y (sh::project, separable)", reY);
    row("reproject the map turned about any axis (sh::projectRotated, per texel)", reAny);
    progress.step("rotation, order " + std::to_string(order));
  }
  progress.finish();
  return doc;
}

}  // namespace shadelab::report
