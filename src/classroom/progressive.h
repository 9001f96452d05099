// The app's reference (or A|B's second image) rendered on the CPU in passes, coarse to fine, on
// a background thread that never blocks the UI: the first pass computes a grid of at most
// kFirstPixels pixels (a slow reference's first estimate in a fraction of a second), each later
// pass the pixels on the grid of half its step not computed before; the preview fills each pixel
// from the computed one of its block. After every pass: the pixels computed so far, and an
// estimate of the preview's error (the relative RMS change of the new pixels from what the
// previous preview showed there). Cancellation is checked before every pixel: a cancelled run
// stops within one pixel's time (a slow reference's pixel: tens of ms).
#pragma once
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "render/frame.h"

namespace shadelab::classroom {

struct Progress {
  uint64_t version = 0;           // the state version it renders
  int pass = 0, passes = 0;       // passes done, of all
  size_t pixelsDone = 0, pixels = 0;
  double estRelError = -1;        // < 0: not known yet (after the first pass)
  double ms = 0;                  // since the start
  bool done = false;              // every pixel computed: the preview is the full image
};

// The run being computed, as it is now (counted per pixel): what the panel shows between passes.
struct LiveProgress {
  bool running = false;
  int pass = 0, passes = 0;             // the pass being computed (1-based; 0: setting up), of all
  size_t passDone = 0, passPixels = 0;  // its pixels computed so far, of its pixels
  double ms = 0;                        // since the start
};

class ProgressiveRender {
 public:
  static constexpr int kFirstPixels = 16;  // 15 at 640x360 (step 128): ~0.15 s of ggx-split-sum's ~20 ms a pixel on 2 threads
  // The first pass's grid step at w x h: the smallest power of two giving at most kFirstPixels.
  static int firstStep(int w, int h);
  ProgressiveRender() = default;
  ~ProgressiveRender();  // cancels every run and waits for them to stop (within a pixel each)
  // Renders job (its technique's reference when `reference`, else its CPU twin); env is kept alive.
  // precompute: run the technique's precompute on the thread first (A|B's second technique).
  void start(const RenderJob& job, const Precomputed& pre, std::shared_ptr<const Environment> env, bool reference,
             uint64_t version, bool precompute = false);
  void cancel();
  bool running() const;
  LiveProgress live() const;
  // The preview after the latest pass, when there is one not taken yet.
  bool take(Image& preview, Progress& progress);
  // Blocks until the run is done (or failed); false when there is none.
  bool wait();
  std::string error() const;  // why the last run failed ("" when it did not)
  // Runs also stop, before their next pixel, once *flag is set: a stop signal's handler sets it,
  // so that the threads stop even while the UI thread is inside a long frame. Lock-free, so
  // that a signal handler may set it.
  void abortOn(const std::atomic<bool>* flag) { abort_ = flag; }
  // Runs also stop, before their next pixel, once the clock passes t (a scripted run's deadline).
  void abortAt(std::chrono::steady_clock::time_point t) { abortAt_ = t; }
  // Called on a run's thread after each pass it publishes and at its end, unless it was stopped:
  // a UI asleep while the reference computes wakes to show it. Must be safe from any thread.
  void wakeOn(void (*wake)()) { wake_ = wake; }
  // How a cancelled run stopped: the milliseconds from its cancel (or stopAll's `since`) to its
  // thread's end, and the pixels finished after the cancel or the abort flag (those in flight:
  // at most one a thread).
  struct Stopped {
    bool stopped = true;       // false: a thread still busy (inside a pixel or a precompute) at the bound
    bool atEnd = false;        // cancelled by stopAll(), else by the start of another run
    int pass = 0, passes = 0;  // the pass it was computing at the cancel (0: setting up), of all
    double ms = 0;
    size_t pixelsAfterCancel = 0;
  };
  // The cancelled runs whose thread has stopped since the last call (runs that had ended before
  // their cancel are left out).
  std::vector<Stopped> reapStopped();
  // Cancels the run and waits at most boundMs for every cancelled run's thread to end; returns
  // those not reaped yet, the run cancelled here last (atEnd, its stop timed from `since`: the
  // moment the end was asked for; left out when it had ended by then).
  std::vector<Stopped> stopAll(double boundMs, std::chrono::steady_clock::time_point since = std::chrono::steady_clock::now());

  struct Shared;

 private:
  std::shared_ptr<Shared> run_;
  const std::atomic<bool>* abort_ = nullptr;
  std::chrono::steady_clock::time_point abortAt_ = std::chrono::steady_clock::time_point::max();
  void (*wake_)() = nullptr;
  std::vector<std::shared_ptr<Shared>> retired_;  // cancelled, maybe still finishing a pixel
};

}  // namespace shadelab::classroom
