// Two kinds of failure, kept apart. Error: every user-facing failure (bad input, a missing
// file, a value out of range); the message is the whole line the user sees ("file:line: what
// went wrong"), and the CLI turns it into exit code != 0. InternalError: a programmer's error
// (a broken invariant, a registry row and its twin disagreeing on a key), raised by
// SHADELAB_ASSERT with the place and the condition; the CLI reports it as a bug (exit code 70).
#pragma once
#include <stdexcept>
#include <string>

namespace shadelab {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct InternalError : std::logic_error {
  using std::logic_error::logic_error;
};

[[noreturn]] inline void assertionFailed(const char* condition, const std::string& what, const char* file, int line) {
  throw InternalError(std::string("internal error at ") + file + ":" + std::to_string(line) + ": " + what + " (" +
                      condition + " is false)");
}

}  // namespace shadelab

// A check of what the code itself guarantees, on in every build (the checks are cheap and sit
// outside per-pixel loops): SHADELAB_ASSERT(cond, "what went wrong, naming the thing").
#define SHADELAB_ASSERT(cond, what) \
  ((cond) ? void(0) : ::shadelab::assertionFailed(#cond, (what), __FILE__, __LINE__))
