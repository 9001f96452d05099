#include "core/process.h"

#include <fcntl.h>
#include <pthread.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/fatal_signals.h"

extern char** environ;

namespace shadelab {

namespace {

constexpr size_t kKeptStderr = 64 * 1024;

double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string formatSeconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", s);
  return b;
}

// Appends what the pipe holds now (it is non-blocking); false at end of file.
bool drain(int fd, std::string& kept) {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n > 0) {
      kept.append(buf, size_t(n));
      if (kept.size() > 2 * kKeptStderr) kept.erase(0, kept.size() - kKeptStderr);
      continue;
    }
    if (n == 0) return false;
    return errno == EINTR || errno == EAGAIN;
  }
}

}  // namespace

std::string ChildResult::status() const {
  if (timedOut) return "ran past its " + formatSeconds(timeLimitS) + " s limit and was killed";
  if (signal) return "was killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with status " + std::to_string(exitCode);
}

std::string ChildResult::lastErrorLine() const {
  size_t end = stderrText.size();
  while (end > 0) {
    const size_t begin = stderrText.rfind('\n', end - 1);
    const size_t from = begin == std::string::npos ? 0 : begin + 1;
    std::string line = stderrText.substr(from, end - from);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) return line.substr(line.find_first_not_of(" \t"));
    if (begin == std::string::npos) break;
    end = begin;
  }
  return "";
}

ChildResult runChild(const std::vector<std::string>& argv, const ChildOptions& o) {
  if (argv.empty() || argv[0].empty()) throw Error("no program to run");
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  int pipeFd[2] = {-1, -1};
  if (o.captureStderr && pipe2(pipeFd, O_CLOEXEC | O_NONBLOCK) != 0)
    throw Error(argv[0] + ": cannot start (pipe: " + std::strerror(errno) + ")");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (o.quietStdout) posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  if (o.captureStderr) posix_spawn_file_actions_adddup2(&fa, pipeFd[1], 2);
  else posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  // The child starts with default dispositions and an empty mask, whatever this process holds.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  sigdelset(&all, SIGXFSZ);  // ignored here on purpose (a failed write, not a death): so there too
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const double t0 = nowMs();
  const int rc = posix_spawn(&pid, a[0], &fa, &attr, a.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (o.captureStderr) close(pipeFd[1]);
  if (rc != 0) {
    if (o.captureStderr) close(pipeFd[0]);
    throw Error(argv[0] + ": cannot start (" + std::strerror(rc) + ")");
  }
  const int watch = fatal::watchChild(pid);
  ChildResult r;
  r.timeLimitS = o.timeLimitS;
  // Wait on the child's pidfd and its stderr together, with the time limit as the deadline.
  const int pfd = int(syscall(SYS_pidfd_open, pid, 0));
  const double deadline = t0 + o.timeLimitS * 1e3;
  bool open = o.captureStderr;
  for (;;) {
    const double left = deadline - nowMs();
    if (left <= 0) {
      kill(pid, SIGKILL);
      r.timedOut = true;
      break;
    }
    pollfd fds[2];
    int n = 0;
    if (pfd >= 0) fds[n++] = {pfd, POLLIN, 0};
    if (open) fds[n++] = {pipeFd[0], POLLIN, 0};
    // Without a pidfd (an old kernel) the child is polled every 5 ms.
    const int wait = pfd >= 0 ? int(std::min(left, 1e9)) + 1 : 5;
    const int got = n ? poll(fds, nfds_t(n), wait) : (usleep(5000), 0);
    if (got < 0 && errno != EINTR) break;
    if (open && got > 0) open = drain(pipeFd[0], r.stderrText);
    if (pfd >= 0) {
      if (got > 0 && (fds[0].revents & POLLIN)) break;
    } else {
      siginfo_t info{};
      if (waitid(P_PID, id_t(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    }
  }
  int status = 0;
  rusage ru{};
  while (wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  r.wallMs = nowMs() - t0;
  fatal::unwatchChild(watch);
  if (pfd >= 0) close(pfd);
  if (o.captureStderr) {
    drain(pipeFd[0], r.stderrText);  // what it wrote last
    close(pipeFd[0]);
    if (r.stderrText.size() > kKeptStderr) r.stderrText.erase(0, r.stderrText.size() - kKeptStderr);
  }
  if (!r.timedOut) {
    if (WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  r.cpuMs = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
  r.peakRssKb = ru.ru_maxrss;
  return r;
}

}  // namespace shadelab

namespace shadelab {

namespace {
extern "C" void* idleThread(void*) { return nullptr; }
}  // namespace

void checkThreadsCanStart(int n) {
  std::vector<pthread_t> started;
  int rc = 0;
  for (int i = 1; i < n; ++i) {
    pthread_t t;
    if ((rc = pthread_create(&t, nullptr, idleThread, nullptr)) != 0) break;
    started.push_back(t);
  }
  for (pthread_t t : started) pthread_join(t, nullptr);
  if (rc != 0)
    throw Error("cannot start the " + std::to_string(n) + " threads the CPU work uses (" + std::strerror(rc) + " after " +
                std::to_string(started.size() + 1) + "): set OMP_NUM_THREADS=" + std::to_string(started.size() + 1) +
                " or raise the process or memory limit (ulimit -u, ulimit -v)");
}

}  // namespace shadelab
