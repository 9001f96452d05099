// The app's reference (or A|B's second image) rendered on the CPU in passes, coarse to fine, on
// a background thread that never blocks the UI: pass k computes the pixels on a grid of step
// 32 / 2^k not computed before; the preview fills each pixel from the computed one of its
// block. After every pass: the pixels computed so far, and an estimate of the preview's error
// (the relative RMS change of the new pixels from what the previous preview showed there).
// A new start() cancels the run before it (checked per row) without waiting for it.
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

class ProgressiveRender {
 public:
  static constexpr int kFirstStep = 32;  // 1/1024 of the pixels first: glossy's 78 s reference -> ~0.1 s
  ProgressiveRender() = default;
  ~ProgressiveRender();  // cancels every run and waits for them to stop (within a row each)
  // Renders job (its technique's reference when `reference`, else its CPU twin); env is kept alive.
  // precompute: run the technique's precompute on the thread first (A|B's second technique).
  void start(const RenderJob& job, const Precomputed& pre, std::shared_ptr<const Environment> env, bool reference,
             uint64_t version, bool precompute = false);
  void cancel();
  bool running() const;
  // The preview after the latest pass, when there is one not taken yet.
  bool take(Image& preview, Progress& progress);
  // Blocks until the run is done (or failed); false when there is none.
  bool wait();
  std::string error() const;  // why the last run failed ("" when it did not)

  struct Shared;

 private:
  std::shared_ptr<Shared> run_;
  std::vector<std::shared_ptr<Shared>> retired_;  // cancelled, maybe still finishing a row
};

}  // namespace shadelab::classroom
