#include "core/output_set.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>

#include "core/error.h"

namespace shadelab {
namespace fs = std::filesystem;

namespace {

// The staging folders alive now, for the signal handler: fixed storage, no allocation there.
constexpr int kSlots = 8;
constexpr size_t kPathMax = 4096;
char g_slots[kSlots][kPathMax];
volatile sig_atomic_t g_used[kSlots];
std::mutex g_mutex;
int g_live = 0;
struct sigaction g_oldInt, g_oldTerm;

// Deletes a folder tree with async-signal-safe calls only (openat, getdents64, unlinkat).
void removeTreeAt(int parent, const char* name, int depth) {
  if (depth > 32) return;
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

extern "C" void onSignal(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i]) removeTreeAt(AT_FDCWD, g_slots[i], 0);
  // Then die of the signal as if there were no handler (exit status 128 + sig).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigaction(sig, &dfl, nullptr);
  raise(sig);
}

int claimSlot(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (path.size() + 1 > kPathMax) throw Error(path + ": path too long for a staging folder");
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i]) continue;
    std::memcpy(g_slots[i], path.c_str(), path.size() + 1);
    g_used[i] = 1;
    if (g_live++ == 0) {
      struct sigaction sa {};
      sa.sa_handler = onSignal;
      sigemptyset(&sa.sa_mask);
      sigaddset(&sa.sa_mask, SIGINT);
      sigaddset(&sa.sa_mask, SIGTERM);
      sigaction(SIGINT, &sa, &g_oldInt);
      sigaction(SIGTERM, &sa, &g_oldTerm);
    }
    return i;
  }
  throw Error(path + ": too many output sets at once");
}

void releaseSlot(int i) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_used[i] = 0;
  if (--g_live == 0) {
    sigaction(SIGINT, &g_oldInt, nullptr);
    sigaction(SIGTERM, &g_oldTerm, nullptr);
  }
}

// SIGINT and SIGTERM held while the files move, so a set is never half moved.
struct HoldSignals {
  sigset_t old;
  HoldSignals() {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &s, &old);
  }
  ~HoldSignals() { pthread_sigmask(SIG_SETMASK, &old, nullptr); }
};

std::string uniqueName() {
  std::random_device rd;
  char b[64];
  std::snprintf(b, sizeof b, ".shadelab-staging-%d-%08x", int(getpid()), unsigned(rd()));
  return b;
}

}  // namespace

OutputSet::OutputSet(std::string root) : root_(root.empty() ? "." : std::move(root)) {}

OutputSet::~OutputSet() {
  if (staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  releaseSlot(slot_);
}

const std::string& OutputSet::stagingFolder() {
  if (!staging_.empty()) return staging_;
  // Inside the first folder on the way to root that exists: the same file system as root, and
  // nothing new is made outside the stage before commit.
  fs::path anchor = fs::path(root_);
  std::error_code ec;
  while (!anchor.empty() && !fs::exists(anchor, ec)) anchor = anchor.parent_path();
  if (anchor.empty()) anchor = ".";
  if (!fs::is_directory(anchor, ec))
    throw Error(root_ + ": " + anchor.string() + " is a file, not a folder");
  const std::string s = (anchor / uniqueName()).string();
  slot_ = claimSlot(s);
  staging_ = s;
  if (!fs::create_directory(staging_, ec) || ec) {
    const std::string why = ec ? ec.message() : "it exists";
    releaseSlot(slot_);
    staging_.clear();
    throw Error(root_ + ": cannot write in " + anchor.string() + " (" + why + ")");
  }
  return staging_;
}

std::string OutputSet::stage(const std::string& relative) {
  const fs::path p = fs::path(stagingFolder()) / relative;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw Error((fs::path(root_) / relative).string() + ": cannot create its folder (" + ec.message() + ")");
  if (std::find(staged_.begin(), staged_.end(), relative) == staged_.end()) staged_.push_back(relative);
  return p.string();
}

std::vector<std::string> OutputSet::commit() {
  std::vector<std::string> rel = staged_, done;
  if (staging_.empty()) return done;
  std::error_code ec;
  std::set<std::string> seen(rel.begin(), rel.end());
  for (auto it = fs::recursive_directory_iterator(staging_, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file()) {
      const std::string r = fs::relative(it->path(), staging_).string();
      // An unfinished temporary of a writer is not an output.
      if (fs::path(r).filename().string().rfind(".", 0) == 0) continue;
      if (seen.insert(r).second) rel.push_back(r);
    }
  // Check every target first: then the moves below cannot fail half way for a reason we know.
  for (auto r = rel.begin(); r != rel.end();) {
    if (!fs::is_regular_file(fs::path(staging_) / *r, ec)) {
      r = rel.erase(r);
      continue;
    }
    const fs::path target = fs::path(root_) / *r;
    if (fs::is_directory(target, ec)) throw Error(target.string() + ": is a folder; nothing was written");
    for (fs::path d = target.parent_path(); !d.empty() && d != d.parent_path(); d = d.parent_path())
      if (fs::exists(d, ec) && !fs::is_directory(d, ec)) throw Error(target.string() + ": " + d.string() + " is a file; nothing was written");
    ++r;
  }
  {
    HoldSignals hold;
    for (const std::string& r : rel) {
      const fs::path target = fs::path(root_) / r;
      fs::create_directories(target.parent_path().empty() ? fs::path(".") : target.parent_path(), ec);
      fs::rename(fs::path(staging_) / r, target, ec);
      if (ec) throw Error(target.string() + ": cannot move the finished file into place (" + ec.message() + ")");
      done.push_back(target.string());
    }
    committed_ = true;
  }
  return done;
}

}  // namespace shadelab
