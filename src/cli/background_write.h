// Files written on a thread of their own beside the caller's work (render's frames): a PNG's
// zlib is one core's work. At most one batch is in flight; finish() waits for it and passes on
// what it threw, so a failed write still fails the command. Each file is written inside a
// fatal::WriteGate on a thread that blocks the fatal signals: a stop signal's cleanup (on the
// caller's thread) waits for the file in flight and no file starts after it, so the staging
// folder it removes is not made again.
#pragma once
#include <exception>
#include <functional>
#include <thread>
#include <utility>
#include <vector>

#include "core/fatal_signals.h"

namespace shadelab::cli {

class BackgroundWrite {
 public:
  BackgroundWrite() = default;
  BackgroundWrite(const BackgroundWrite&) = delete;
  BackgroundWrite& operator=(const BackgroundWrite&) = delete;
  ~BackgroundWrite() {
    if (thread_.joinable()) thread_.join();
  }
  // Waits for the batch in flight (throwing what it threw), then starts this one: each job writes
  // one file.
  void start(std::vector<std::function<void()>> files) {
    finish();
    thread_ = std::thread([this, fs = std::move(files)] {
      fatal::blockInThisThread();
      try {
        for (const auto& file : fs) {
          const fatal::WriteGate gate;
          if (!gate.open()) return;  // the process is being stopped
          file();
        }
      } catch (...) {
        error_ = std::current_exception();
      }
    });
  }
  void finish() {
    if (thread_.joinable()) thread_.join();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  std::thread thread_;
  std::exception_ptr error_;
};

}  // namespace shadelab::cli
