// What a signal that ends the process undoes first: the staging folders and temporary files
// being written are deleted and the children being waited for are killed, then the process dies
// of the signal as it would have (exit status 128 + signal). Every catchable signal whose
// default action ends the process is covered (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGUSR1,
// SIGPIPE, SIGXCPU, real-time signals, ...) except those ignored; a handler that was there runs
// after the cleanup. SIGKILL cannot be caught: stale staging is removed by the next run instead
// (output_set.h: removeStaleTemporaries). The handler uses async-signal-safe calls only.
#pragma once
#include <signal.h>
#include <sys/types.h>

#include <string>

namespace shadelab::fatal {

// Returns a slot for unwatchPath; throws Error when the table (16 paths) is full or the path
// longer than PATH_MAX.
int watchPath(const std::string& path);
void unwatchPath(int slot);
int watchChild(pid_t pid);
void unwatchChild(int slot);

// Every covered signal blocked in this thread for a scope (a set's final moves): it is then
// delivered when the scope ends, after the moves, never half way through them.
class Hold {
 public:
  Hold();
  ~Hold();
  Hold(const Hold&) = delete;
  Hold& operator=(const Hold&) = delete;
 private:
  sigset_t old_;
};

// A file written by a thread of one's own (cli/background_write.h) beside the thread a signal
// lands on: the cleanup waits for the file in flight (the signal is taken again when the gate
// ends), and once a cleanup has begun no gate opens, so no file is started after it (its
// writeAtomically would make the removed staging folder again). The writing thread calls
// blockInThisThread first, so the cleanup never runs on it.
class WriteGate {
 public:
  WriteGate();
  ~WriteGate();
  WriteGate(const WriteGate&) = delete;
  WriteGate& operator=(const WriteGate&) = delete;
  bool open() const { return open_; }  // false: a cleanup has begun; write nothing
 private:
  bool open_;
};

// Every covered signal blocked in the calling thread for its life (a gated writer's thread).
void blockInThisThread();

// Called once at start-up: SIGXFSZ (a file over `ulimit -f`) is ignored, so that the write
// fails with EFBIG and is reported in one line like any other failed write.
void ignoreFileSizeSignal();

}  // namespace shadelab::fatal
