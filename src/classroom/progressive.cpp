#include "classroom/progressive.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <thread>

#include "core/error.h"
#include "render/frame.h"
#include "render/cpu_renderer.h"

namespace shadelab::classroom {

// The passes as a resumable loop, so that a build without threads (the browser's, app/web) can
// run them a slice of pixels at a time between frames; with threads one call runs a whole pass.
struct ProgressivePasses {
  std::unique_ptr<CpuFrame> frame;
  Image computed, preview;
  int passes = 1, pass = 0, step = 1;
  std::vector<int> todo;  // the pass's pixels (y * width + x) not computed before
  size_t next = 0;        // todo[next..] are left
  double change = 0, norm = 0;
};

struct ProgressiveRender::Shared {
  RenderJob job;
  Precomputed pre;
  std::shared_ptr<const Environment> env;
  bool reference = false, precompute = false;
  std::atomic<bool> cancel{false};
  const std::atomic<bool>* abort = nullptr;  // abortOn()'s flag
  std::chrono::steady_clock::time_point abortAt = std::chrono::steady_clock::time_point::max();
  void (*wake)() = nullptr;  // wakeOn()'s
  // The pass being computed, counted per pixel for live().
  std::atomic<int> livePass{0}, livePasses{0};
  std::atomic<size_t> livePassDone{0}, livePassPixels{0};
  std::atomic<size_t> finishedStopping{0};  // pixels finished with the cancel or the abort flag set
  int passAtCancel = 0, passesAtCancel = 0;
  bool cancelledAtEnd = false;
  mutable std::mutex m;
  std::condition_variable cv;
  Image preview;
  Progress progress;
  bool fresh = false, finished = false;
  std::string error;
  std::chrono::steady_clock::time_point started, ended;
  std::chrono::steady_clock::time_point stopFrom;  // what its stop is timed from: its cancel, or stopAll's `since`
#ifdef __EMSCRIPTEN__
  std::unique_ptr<ProgressivePasses> passes;  // the run, advanced by take() a slice at a time
#endif
};

namespace {

#ifdef __EMSCRIPTEN__
constexpr int kWebSlicePixels = 4;  // the browser's slice between two clock checks: ~80 ms of a slow reference's pixels
#endif

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

bool stopping(const ProgressiveRender::Shared& s) {
  return s.cancel.load(std::memory_order_relaxed) || (s.abort && s.abort->load(std::memory_order_relaxed)) ||
         (s.abortAt != Clock::time_point::max() && Clock::now() >= s.abortAt);
}

// The pixels of the pass at `step` (the first pass when `first`): the grid of that step, less
// the grid of twice it, computed before.
std::vector<int> passPixels(int w, int h, int step, bool first) {
  std::vector<int> v;
  for (int y = 0; y < h; y += step)
    for (int x = 0; x < w; x += step)
      if (first || x % (2 * step) != 0 || y % (2 * step) != 0) v.push_back(y * w + x);
  return v;
}

// At most maxPixels more pixels of the current pass (< 0: the rest of it); true when the run is over.
bool advance(ProgressiveRender::Shared& s, ProgressivePasses& p, int maxPixels) {
  const int w = s.job.width, h = s.job.height;
  try {
    if (!p.frame) {
      if (s.precompute) s.pre = precomputeFor(s.job);
      if (stopping(s)) return true;
      p.frame = std::make_unique<CpuFrame>(s.job, s.pre, s.reference);
      p.computed = Image(w, h), p.preview = Image(w, h);
      p.step = ProgressiveRender::firstStep(w, h);
      for (int step = p.step; step > 1; step /= 2) ++p.passes;
      p.todo = passPixels(w, h, p.step, true), p.next = 0;
      s.livePassPixels = p.todo.size(), s.livePassDone = 0, s.livePasses = p.passes, s.livePass = 1;
      return false;
    }
    const int step = p.step, pass = p.pass;
    const int begin = int(p.next), end = maxPixels < 0 ? int(p.todo.size()) : int(std::min(p.todo.size(), p.next + size_t(maxPixels)));
    const CpuFrame& frame = *p.frame;
    const std::vector<int>& todo = p.todo;
    Image& computed = p.computed;
    const Image& preview = p.preview;
    double change = 0, norm = 0;
    // One pixel at a time, cancellation checked before each: a slow reference's row takes seconds.
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : change, norm)
    for (int i = begin; i < end; ++i) {
      if (stopping(s)) continue;
      const int x = todo[size_t(i)] % w, y = todo[size_t(i)] / w;
      const glm::vec3 v = frame.pixel(x, y);
      computed.at(x, y) = v;
      if (pass > 0) {
        const glm::vec3 d = v - preview.at(x, y);
        change += glm::dot(d, d), norm += glm::dot(v, v);
      }
      s.livePassDone.fetch_add(1, std::memory_order_relaxed);
      if (stopping(s)) s.finishedStopping.fetch_add(1, std::memory_order_relaxed);  // it was in flight
    }
    if (stopping(s)) return true;
    p.change += change, p.norm += norm;
    p.next = size_t(end);
    if (p.next < p.todo.size()) return false;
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
      s.progress.ms = msBetween(s.started, Clock::now());
      s.progress.done = step == 1;
      s.fresh = true;
    }
    if (s.wake && !stopping(s)) s.wake();
    if (step == 1) return true;
    p.step /= 2, ++p.pass, p.change = p.norm = 0;
    p.todo = passPixels(w, h, p.step, false), p.next = 0;
    s.livePassPixels = p.todo.size(), s.livePassDone = 0, s.livePass = p.pass + 1;
    return false;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(s.m);
    s.error = e.what();
    return true;
  }
}

void finish(ProgressiveRender::Shared& s) {
  std::lock_guard<std::mutex> lock(s.m);
  s.finished = true, s.ended = Clock::now();
  s.cv.notify_all();
}

#ifndef __EMSCRIPTEN__
void renderPasses(const std::shared_ptr<ProgressiveRender::Shared>& s) {
  ProgressivePasses p;
  while (!advance(*s, p, -1)) {
  }
  finish(*s);
  if (s->wake && !stopping(*s)) s->wake();  // the run has ended (an error to show, or the last pass already shown)
}
#endif

}  // namespace

int ProgressiveRender::firstStep(int w, int h) {
  int step = 1;
  while (size_t((w + step - 1) / step) * size_t((h + step - 1) / step) > size_t(kFirstPixels)) step *= 2;
  return step;
}

ProgressiveRender::~ProgressiveRender() {
  cancel();
  for (const auto& r : retired_) {  // each stops at its next pixel: static data must outlive it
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
  s->abort = abort_, s->abortAt = abortAt_, s->wake = wake_;
  s->progress.version = version;
  s->started = Clock::now();
  run_ = s;
#ifdef __EMSCRIPTEN__
  s->passes = std::make_unique<ProgressivePasses>();  // no threads: take() advances it between frames
#else
  std::thread([s] { renderPasses(s); }).detach();  // owns what it reads; ends at the next pixel when cancelled
#endif
}

void ProgressiveRender::cancel() {
  if (run_) {
    std::lock_guard<std::mutex> lock(run_->m);
    run_->cancel = true;
    if (!run_->cancelledAtEnd) run_->stopFrom = Clock::now();
    run_->passAtCancel = run_->livePass, run_->passesAtCancel = run_->livePasses;
#ifdef __EMSCRIPTEN__
    if (!run_->finished) run_->finished = true, run_->ended = Clock::now();  // nothing runs between frames
#endif
    retired_.push_back(run_);
  }
  run_.reset();
}

namespace {

// Under r.m.
ProgressiveRender::Stopped stoppedOf(const ProgressiveRender::Shared& r) {
  ProgressiveRender::Stopped st;
  st.stopped = r.finished, st.atEnd = r.cancelledAtEnd;
  st.pass = r.passAtCancel, st.passes = r.passesAtCancel;
  st.ms = std::max(0.0, msBetween(r.stopFrom, r.finished ? r.ended : Clock::now()));
  st.pixelsAfterCancel = r.finishedStopping;
  return st;
}

}  // namespace

std::vector<ProgressiveRender::Stopped> ProgressiveRender::reapStopped() {
  std::vector<Stopped> out;
  std::erase_if(retired_, [&](const std::shared_ptr<Shared>& r) {
    std::lock_guard<std::mutex> lock(r->m);
    if (!r->finished) return false;
    if (r->ended > r->stopFrom) out.push_back(stoppedOf(*r));  // else it had ended before: nothing stopped
    return true;
  });
  return out;
}

std::vector<ProgressiveRender::Stopped> ProgressiveRender::stopAll(double boundMs, std::chrono::steady_clock::time_point since) {
  if (run_) {
    std::lock_guard<std::mutex> lock(run_->m);
    run_->cancelledAtEnd = true, run_->stopFrom = std::min(since, Clock::now());
  }
  cancel();
  const auto until = Clock::now() + std::chrono::microseconds(int64_t(boundMs * 1000));
  std::vector<Stopped> out;
  for (const auto& r : retired_) {
    std::unique_lock<std::mutex> lock(r->m);
    r->cv.wait_until(lock, until, [&] { return r->finished; });
    if (!r->finished || r->ended > r->stopFrom) out.push_back(stoppedOf(*r));
  }
  // Those still busy stay: the destructor waits for them, unless the process ends first.
  std::erase_if(retired_, [](const std::shared_ptr<Shared>& r) {
    std::lock_guard<std::mutex> lock(r->m);
    return r->finished;
  });
  return out;
}

bool ProgressiveRender::running() const {
  if (!run_) return false;
  std::lock_guard<std::mutex> lock(run_->m);
  return !run_->finished;
}

LiveProgress ProgressiveRender::live() const {
  LiveProgress l;
  if (!run_) return l;
  {
    std::lock_guard<std::mutex> lock(run_->m);
    l.running = !run_->finished;
  }
  l.pass = run_->livePass, l.passes = run_->livePasses;
  l.passDone = run_->livePassDone, l.passPixels = run_->livePassPixels;
  l.ms = msBetween(run_->started, Clock::now());
  return l;
}

bool ProgressiveRender::take(Image& preview, Progress& progress) {
  if (!run_) return false;
#ifdef __EMSCRIPTEN__
  // About 30 ms of pixels per frame: the page stays responsive while the reference refines.
  const auto until = Clock::now() + std::chrono::milliseconds(30);
  while (!run_->finished && Clock::now() < until)
    if (advance(*run_, *run_->passes, kWebSlicePixels)) finish(*run_);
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
