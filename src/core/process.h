// Child processes, started from an argument vector (posix_spawn): no shell ever parses a path,
// so quotes, ';', '$()', spaces and newlines in it are just characters. Every child has a time
// limit, its exit status and signal are reported, its stderr is kept (the last lines, for the
// one error line), and a signal that ends this process kills the children it is waiting for.
#pragma once
#include <string>
#include <vector>

namespace shadelab {

struct ChildOptions {
  double timeLimitS = 600;      // killed (SIGKILL) past this; the result says so
  bool quietStdout = true;      // stdout to /dev/null (else this process's stdout)
  bool captureStderr = true;    // stderr kept for the report (else /dev/null)
};

struct ChildResult {
  int exitCode = -1;     // when it exited
  int signal = 0;        // when a signal ended it
  bool timedOut = false; // killed at the time limit
  double timeLimitS = 0;
  double wallMs = 0, cpuMs = 0;  // cpu: user + system (wait4)
  long peakRssKb = 0;            // ru_maxrss
  std::string stderrText;        // the last 64 KiB of its stderr
  bool ok() const { return !timedOut && signal == 0 && exitCode == 0; }
  // "exited with status 2" | "was killed by signal 15 (Terminated)" | "ran past its 60 s limit
  // and was killed".
  std::string status() const;
  // The last non-empty line of its stderr (a Python traceback's "OSError: ..."), or "".
  std::string lastErrorLine() const;
};

// Starts argv[0] (a path; not looked up in PATH) with argv, stdin from /dev/null, and waits for
// it. Throws Error when it cannot be started.
ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& options = {});

}  // namespace shadelab

namespace shadelab {

// Starts and joins n - 1 threads as OpenMP's team would (default attributes): throws Error
// "cannot start the N threads ..." when the process may not (ulimit -u, ulimit -v, a container's
// pids limit), before libgomp would print its own line and exit half way through a run.
void checkThreadsCanStart(int n);

}  // namespace shadelab
