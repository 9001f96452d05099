#include "classroom/progressive.h"

#include <cmath>
#include <condition_variable>
#include <thread>

#include "core/error.h"
#include "render/cpu_frame.h"

namespace shadelab::classroom {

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
};

namespace {

void renderPasses(const std::shared_ptr<ProgressiveRender::Shared>& s) {
  const int w = s->job.width, h = s->job.height;
  try {
    if (s->precompute) s->pre = precomputeFor(s->job);
    const CpuFrame frame(s->job, s->pre, s->reference);
    Image computed(w, h), preview(w, h);
    int passes = 1;
    for (int step = ProgressiveRender::kFirstStep; step > 1; step /= 2) ++passes;
    size_t done = 0;
    int pass = 0;
    for (int step = ProgressiveRender::kFirstStep; step >= 1; step /= 2, ++pass) {
      double change = 0, norm = 0;
      std::atomic<bool> stop{false};
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : change, norm)
      for (int y = 0; y < h; y += step) {
        if (stop || s->cancel) {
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
      if (s->cancel) break;
      // The preview: every pixel from the computed one of its step x step block.
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) preview.at(x, y) = computed.at(x - x % step, y - y % step);
      done = size_t((w + step - 1) / step) * size_t((h + step - 1) / step);
      std::lock_guard<std::mutex> lock(s->m);
      s->preview = preview;
      s->progress.pass = pass + 1, s->progress.passes = passes;
      s->progress.pixelsDone = done, s->progress.pixels = size_t(w) * size_t(h);
      // The change at this pass measures the previous preview's error; this one's is smaller.
      s->progress.estRelError = step == 1 ? 0.0 : pass > 0 && norm > 0 ? std::sqrt(change / norm) : -1.0;
      s->progress.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s->started).count();
      s->progress.done = step == 1;
      s->fresh = true;
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(s->m);
    s->error = e.what();
  }
  std::lock_guard<std::mutex> lock(s->m);
  s->finished = true;
  s->cv.notify_all();
}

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
  std::thread([s] { renderPasses(s); }).detach();  // owns what it reads; ends at the next row when cancelled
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
  std::lock_guard<std::mutex> lock(run_->m);
  if (!run_->fresh) return false;
  preview = run_->preview, progress = run_->progress;
  run_->fresh = false;
  return true;
}

bool ProgressiveRender::wait() {
  if (!run_) return false;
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
