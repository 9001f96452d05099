// Files written on a thread of their own beside the caller's work (render's frames, bench's case
// images): a PNG's zlib is one core's work. At most one write is in flight; finish() waits for it
// and passes on what it threw, so a failed write still fails the command.
#pragma once
#include <exception>
#include <functional>
#include <thread>
#include <utility>

namespace shadelab::cli {

class BackgroundWrite {
 public:
  BackgroundWrite() = default;
  BackgroundWrite(const BackgroundWrite&) = delete;
  BackgroundWrite& operator=(const BackgroundWrite&) = delete;
  ~BackgroundWrite() {
    if (thread_.joinable()) thread_.join();
  }
  // Waits for the write in flight (throwing what it threw), then starts this one.
  void start(std::function<void()> work) {
    finish();
    thread_ = std::thread([this, w = std::move(work)] {
      try {
        w();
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
