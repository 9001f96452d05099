#include "core/fatal_signals.h"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <vector>

#include "core/error.h"

namespace shadelab::fatal {

namespace {

// Fixed storage: the handler allocates nothing.
constexpr int kPaths = 16, kChildren = 8;
char g_paths[kPaths][PATH_MAX];
volatile sig_atomic_t g_pathUsed[kPaths];
volatile pid_t g_children[kChildren];  // 0: free
std::mutex g_mutex;
int g_live = 0;  // paths and children watched
// While a thread holds the signals (its moves) or a gated writer writes a file, a signal arriving
// in another thread waits for them: g_pending, raised by the last to end. g_stopping: a cleanup
// has begun, so a gated writer starts no file more. Lock-free atomics (async-signal-safe), and
// sequentially consistent: a writer's enter-then-check and the handler's stop-then-check never
// both miss each other.
std::atomic<int> g_holding{0}, g_writing{0}, g_pending{0}, g_stopping{0};
static_assert(std::atomic<int>::is_always_lock_free);

// The catchable signals whose default action ends the process. The synchronous crash signals
// (SIGSEGV, SIGBUS, SIGFPE, SIGILL) are left to their defaults and to sanitizers: a handler may
// not even run there (an overflowed stack); their staging is removed by the next run.
std::vector<int> coveredSignals() {
  std::vector<int> s = {SIGHUP, SIGINT, SIGQUIT, SIGABRT, SIGUSR1, SIGUSR2, SIGPIPE, SIGALRM, SIGTERM, SIGSTKFLT,
                        SIGXCPU, SIGXFSZ, SIGVTALRM, SIGPROF, SIGPOLL, SIGPWR};
  for (int r = SIGRTMIN; r <= SIGRTMAX; ++r) s.push_back(r);
  return s;
}

// What each signal did before ours (fixed storage, read by the handler): run after the cleanup.
struct sigaction g_old[NSIG];
volatile sig_atomic_t g_installed[NSIG];

// Deletes a folder tree (or a file) with async-signal-safe calls only (openat, getdents64, unlinkat).
void removeTreeAt(int parent, const char* name, int depth) {
  if (depth > 64) return;
  const int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    unlinkat(parent, name, 0);
    return;
  }
  alignas(8) char buf[4096];
  for (;;) {
    const long n = syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      struct Entry { unsigned long long ino; long long off; unsigned short reclen; unsigned char type; char name[1]; };
      const Entry* e = reinterpret_cast<const Entry*>(buf + off);
      off += e->reclen;
      if (std::strcmp(e->name, ".") == 0 || std::strcmp(e->name, "..") == 0) continue;
      if (e->type == DT_DIR) removeTreeAt(fd, e->name, depth + 1);
      else if (unlinkat(fd, e->name, 0) != 0) removeTreeAt(fd, e->name, depth + 1);
    }
  }
  close(fd);
  unlinkat(parent, name, AT_REMOVEDIR);
}

extern "C" void onFatalSignal(int sig) {
  g_stopping = 1;
  if (g_holding > 0 || g_writing > 0) {
    g_pending = sig;
    return;
  }
  for (int i = 0; i < kChildren; ++i)
    if (const pid_t p = g_children[i]; p > 0) kill(p, SIGKILL);
  for (int i = 0; i < kPaths; ++i)
    if (g_pathUsed[i]) removeTreeAt(AT_FDCWD, g_paths[i], 0);
  // Then what the signal did before: the default (die of it, delivered when this returns), or
  // the handler that was there.
  if (sig > 0 && sig < NSIG && g_installed[sig]) {
    g_installed[sig] = 0;
    sigaction(sig, &g_old[sig], nullptr);
  } else {
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, nullptr);
  }
  raise(sig);
}

// Under g_mutex.
void retain() {
  if (g_live++ > 0) return;
  struct sigaction sa {};
  sa.sa_handler = onFatalSignal;
  sigemptyset(&sa.sa_mask);
  const std::vector<int> sigs = coveredSignals();
  for (int s : sigs) sigaddset(&sa.sa_mask, s);  // one cleanup, not interrupted by another
  for (int s : sigs) {
    struct sigaction cur {};
    if (s <= 0 || s >= NSIG || sigaction(s, nullptr, &cur) != 0) continue;
    // An ignored signal cannot end the process: left ignored.
    if (!(cur.sa_flags & SA_SIGINFO) && cur.sa_handler == SIG_IGN) continue;
    g_old[s] = cur;
    if (sigaction(s, &sa, nullptr) == 0) g_installed[s] = 1;
  }
}

void release() {
  if (--g_live > 0) return;
  for (int s = 1; s < NSIG; ++s)
    if (g_installed[s]) {
      g_installed[s] = 0;
      sigaction(s, &g_old[s], nullptr);
    }
}

}  // namespace

int watchPath(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (path.size() + 1 > PATH_MAX) throw Error(path.substr(0, 80) + "...: path too long for a temporary");
  for (int i = 0; i < kPaths; ++i) {
    if (g_pathUsed[i]) continue;
    std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
    g_pathUsed[i] = 1;
    retain();
    return i;
  }
  throw Error(path + ": too many temporaries at once");
}

void unwatchPath(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_pathUsed[slot] = 0;
  release();
}

int watchChild(pid_t pid) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kChildren; ++i) {
    if (g_children[i] != 0) continue;
    g_children[i] = pid;
    retain();
    return i;
  }
  return -1;  // not watched: the child may outlive a killed parent, nothing worse
}

void unwatchChild(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_children[slot] = 0;
  release();
}

namespace {
sigset_t covered() {
  sigset_t s;
  sigemptyset(&s);
  for (int sig : coveredSignals()) sigaddset(&s, sig);
  return s;
}
}  // namespace

Hold::Hold() {
  const sigset_t s = covered();
  pthread_sigmask(SIG_BLOCK, &s, &old_);
  ++g_holding;
}

Hold::~Hold() {
  --g_holding;
  pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  if (g_holding == 0 && g_writing == 0)
    if (const int sig = g_pending.exchange(0); sig != 0) raise(sig);  // what another thread received meanwhile
}

void blockInThisThread() {
  const sigset_t s = covered();
  pthread_sigmask(SIG_BLOCK, &s, nullptr);
}

WriteGate::WriteGate() {
  ++g_writing;
  open_ = g_stopping == 0;  // read after the count is up: a cleanup that began before waits or is seen here
}

WriteGate::~WriteGate() {
  if (--g_writing == 0 && g_holding == 0)
    // To the process, not this thread (which blocks the signals): a thread that does not takes it.
    if (const int sig = g_pending.exchange(0); sig != 0) kill(getpid(), sig);
}

void ignoreFileSizeSignal() { signal(SIGXFSZ, SIG_IGN); }

}  // namespace shadelab::fatal
