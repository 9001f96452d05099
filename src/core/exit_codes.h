// Every exit code shadelab ends with, and what it means: the CLI returns these constants, and
// `shadelab list --exit-codes --markdown` prints the table docs/usage.md holds (the drift test
// compares the two). A code is a row here before any command returns it.
#pragma once
#include <array>

namespace shadelab::exitcode {

struct ExitCode {
  int code;
  const char* commands;  // which commands end with it
  const char* meaning;
};

inline constexpr ExitCode kOk{0, "every command", "success (compare: every technique passed)"};
inline constexpr ExitCode kError{
    1, "every command but compare",
    "an error: bad input, a refused flag or value (the command line's own errors included), a missing or unreadable "
    "file, a failed write; one `error:` line, no output written"};
inline constexpr ExitCode kAdviseNone{1, "`advise`", "nothing measured is within the budget (the most accurate is printed)"};
inline constexpr ExitCode kCompareWarn{1, "`compare`", "warn: a technique is above the warn level, none above the fail level"};
inline constexpr ExitCode kCompareFail{2, "`compare`", "fail: a technique is above a fail level"};
inline constexpr ExitCode kCompareError{3, "`compare`", "an error, as 1 is for the other commands"};
inline constexpr ExitCode kInternal{70, "every command", "a bug in shadelab (EX_SOFTWARE): the line says where; please report it"};
// Not returned: the process dies of the signal after its cleanup (fatal_signals.h), and the shell
// reports 128 + the signal's number.
inline constexpr ExitCode kSignal{128, "every command",
                                  "as the shell reports it: ended by signal N (Ctrl-C: 130, SIGTERM: 143) after deleting "
                                  "what it was writing"};

inline constexpr std::array kAll{kOk, kError, kAdviseNone, kCompareWarn, kCompareFail, kCompareError, kInternal, kSignal};

}  // namespace shadelab::exitcode
