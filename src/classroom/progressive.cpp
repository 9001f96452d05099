#include "classroom/progressive.h"

#include <cmath>
#include <condition_variable>
#include <thread>

#include "core/error.h"
#include "render/frame.h"
#include "render/cpu_renderer.h"

namespace shadelab::classroom {

// The passes as a resumable loop, so that a build without threads (the browser's, app/web) can
// run them a slice of rows at a time between frames; with threads one call runs them all.
struct ProgressivePasses {
  std::unique_ptr<CpuFrame> frame;
  Image computed, preview;
  int passes = 1, pass = 0, step = ProgressiveRender::kFirstStep, y = 0;
  double change = 0, norm = 0;
};

struct ProgressiveRender::Shared {
  RenderJob job;
  Precomputed pre;
  std::shared_ptr<const Environment> env;
  bool reference = false, precompute = false;
  std::atomic<bool> cancel{false};
  mutable std::mutex m;
  std::condition_variable cv;
  Image preview;
  Progress progress;
  bool fresh = false, finished = false;
  std::string error;
  std::chrono::steady_clock::time_point started;
#ifdef __EMSCRIPTEN__
  std::unique_ptr<ProgressivePasses> passes;  // the run, advanced by take() a slice at a time
#endif
};

namespace {

// Rows [y, y + rows) of the current pass (rows < 0: to its end); true when the run is over.
bool advance(ProgressiveRender::Shared& s, ProgressivePasses& p, int rows) {
  const int w = s.job.width, h = s.job.height;
  try {
    if (!p.frame) {
      if (s.precompute) s.pre = precomputeFor(s.job);
      p.frame = std::make_unique<CpuFrame>(s.job, s.pre, s.reference);
      p.computed = Image(w, h), p.preview = Image(w, h);
      for (int step = ProgressiveRender::kFirstStep; step > 1; step /= 2) ++p.passes;
      return false;
    }
    const int step = p.step, pass = p.pass, y1 = rows < 0 ? h : std::min(h, p.y + rows * step);
    const CpuFrame& frame = *p.frame;
    Image& computed = p.computed;
    const Image& preview = p.preview;
    double change = 0, norm = 0;
    std::atomic<bool> stop{false};
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : change, norm)
    for (int y = p.y; y < y1; y += step) {
      if (stop || s.cancel) {
        stop = true;
        continue;
      }
      for (int x = 0; x < w; x += step) {
        const bool before = pass > 0 && x % (2 * step) == 0 && y % (2 * step) == 0;
        if (before) continue;
        const glm::vec3 v = frame.pixel(x, y);
        computed.at(x, y) = v;
        if (pass > 0) {
          const glm::vec3 d = v - preview.at(x, y);
          change += glm::dot(d, d), norm += glm::dot(v, v);
        }
      }
    }
    if (s.cancel) return true;
    p.change += change, p.norm += norm;
    p.y = y1 + (step - (y1 - p.y) % step) % step;
    if (p.y < h) return false;
    // The preview: every pixel from the computed one of its step x step block.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) p.preview.at(x, y) = computed.at(x - x % step, y - y % step);
    const size_t done = size_t((w + step - 1) / step) * size_t((h + step - 1) / step);
    {
      std::lock_guard<std::mutex> lock(s.m);
      s.preview = p.preview;
      s.progress.pass = pass + 1, s.progress.passes = p.passes;
      s.progress.pixelsDone = done, s.progress.pixels = size_t(w) * size_t(h);
      // The change at this pass measures the previous preview's error; this one's is smaller.
      s.progress.estRelError = step == 1 ? 0.0 : pass > 0 && p.norm > 0 ? std::sqrt(p.change / p.norm) : -1.0;
      s.progress.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s.started).count();
      s.progress.done = step == 1;
      s.fresh = true;
    }
    if (step == 1) return true;
    p.step /= 2, ++p.pass, p.y = 0, p.change = p.norm = 0;
    return false;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(s.m);
    s.error = e.what();
    return true;
  }
}

void finish(ProgressiveRender::Shared& s) {
  std::lock_guard<std::mutex> lock(s.m);
  s.finished = true;
  s.cv.notify_all();
}

#ifndef __EMSCRIPTEN__
void renderPasses(const std::shared_ptr<ProgressiveRender::Shared>& s) {
  ProgressivePasses p;
  while (!advance(*s, p, -1)) {
  }
  finish(*s);
}
#endif

}  // namespace

ProgressiveRender::~ProgressiveRender() {
  cancel();
  for (const auto& r : retired_) {  // each stops at its next row: static data must outlive it
    std::unique_lock<std::mutex> lock(r->m);
    r->cv.wait(lock, [&] { return r->finished; });
  }
}

void ProgressiveRender::start(const RenderJob& job, const Precomputed& pre, std::shared_ptr<const Environment> env,
                              bool reference, uint64_t version, bool precompute) {
  cancel();
  auto s = std::make_shared<Shared>();
  s->job = job, s->pre = pre, s->env = std::move(env), s->reference = reference;
  s->job.env = s->env.get();
  s->precompute = precompute;
  s->progress.version = version;
  s->started = std::chrono::steady_clock::now();
  run_ = s;
#ifdef __EMSCRIPTEN__
  s->passes = std::make_unique<ProgressivePasses>();  // no threads: take() advances it between frames
#else
  std::thread([s] { renderPasses(s); }).detach();  // owns what it reads; ends at the next row when cancelled
#endif
}

void ProgressiveRender::cancel() {
  if (run_) run_->cancel = true, retired_.push_back(run_);
  run_.reset();
  std::erase_if(retired_, [](const std::shared_ptr<Shared>& r) {
    std::lock_guard<std::mutex> lock(r->m);
    return r->finished;
  });
}

bool ProgressiveRender::running() const {
  if (!run_) return false;
  std::lock_guard<std::mutex> lock(run_->m);
  return !run_->finished;
}

bool ProgressiveRender::take(Image& preview, Progress& progress) {
  if (!run_) return false;
#ifdef __EMSCRIPTEN__
  // About 30 ms of rows per frame: the page stays responsive while the reference refines.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(30);
  while (!run_->finished && std::chrono::steady_clock::now() < until)
    if (advance(*run_, *run_->passes, 4)) finish(*run_);
#endif
  std::lock_guard<std::mutex> lock(run_->m);
  if (!run_->fresh) return false;
  preview = run_->preview, progress = run_->progress;
  run_->fresh = false;
  return true;
}

bool ProgressiveRender::wait() {
  if (!run_) return false;
#ifdef __EMSCRIPTEN__
  while (!run_->finished)
    if (advance(*run_, *run_->passes, -1)) finish(*run_);
#endif
  std::unique_lock<std::mutex> lock(run_->m);
  run_->cv.wait(lock, [&] { return run_->finished; });
  return true;
}

std::string ProgressiveRender::error() const {
  if (!run_) return "";
  std::lock_guard<std::mutex> lock(run_->m);
  return run_->error;
}

}  // namespace shadelab::classroom
