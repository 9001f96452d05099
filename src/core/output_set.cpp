#include "core/output_set.h"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "core/error.h"
#include "core/fatal_signals.h"
#include "core/limits.h"

namespace shadelab {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingPrefix = ".shadelab-staging-";

std::string uniqueName() {
  std::random_device rd;
  char b[64];
  std::snprintf(b, sizeof b, "%s%d-%08x", kStagingPrefix, int(getpid()), unsigned(rd()));
  return b;
}

// The first folder on the way to p that exists ("." for a relative path with none).
fs::path existingAncestor(fs::path p) {
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  return p.empty() ? fs::path(".") : p;
}

bool deviceOf(const fs::path& p, dev_t& dev) {
  struct stat st {};
  if (stat(p.c_str(), &st) != 0) return false;
  dev = st.st_dev;
  return true;
}

// A staging folder in `anchor`, watched by the signal handler; throws Error naming `what`.
std::string makeStaging(const fs::path& anchor, const std::string& what, int& slot) {
  std::error_code ec;
  if (!fs::is_directory(anchor, ec)) throw Error(what + ": " + anchor.string() + " is a file, not a folder");
  removeStaleTemporaries(anchor.string());
  const std::string s = (anchor / uniqueName()).string();
  slot = fatal::watchPath(s);
  if (!fs::create_directory(s, ec) || ec) {
    const std::string why = ec ? ec.message() : "it exists";
    fatal::unwatchPath(slot);
    slot = -1;
    throw Error(what + ": cannot write in " + anchor.string() + " (" + why + ")");
  }
  return s;
}

// The pid in ".shadelab-staging-<pid>-..." or ".<name>.partial.<pid>...", or 0.
pid_t pidOfTemporary(const std::string& name) {
  size_t at = std::string::npos;
  if (name.rfind(kStagingPrefix, 0) == 0) at = std::strlen(kStagingPrefix);
  else if (name.size() > 1 && name[0] == '.') {
    const size_t p = name.find(".partial.", 1);
    if (p != std::string::npos) at = p + 9;
  }
  if (at == std::string::npos || at >= name.size() || !std::isdigit((unsigned char)name[at])) return 0;
  long long pid = 0;
  for (size_t i = at; i < name.size() && std::isdigit((unsigned char)name[i]) && pid < (1LL << 31); ++i) pid = pid * 10 + (name[i] - '0');
  return pid > 0 && pid < (1LL << 31) ? pid_t(pid) : 0;
}

}  // namespace

void removeStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const pid_t pid = pidOfTemporary(name);
    if (pid <= 0 || pid == getpid()) continue;
    if (kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask): kept
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

OutputSet::OutputSet(std::string root) : root_(root.empty() ? "." : std::move(root)), given_(root_ != ".") {}

OutputSet::~OutputSet() {
  std::error_code ec;
  for (size_t i = 0; i < extraStaging_.size(); ++i) {
    fs::remove_all(extraStaging_[i], ec);
    fatal::unwatchPath(extraSlots_[i]);
  }
  if (staging_.empty()) return;
  fs::remove_all(staging_, ec);
  fatal::unwatchPath(slot_);
}

const std::string& OutputSet::stagingFolder() {
  if (!staging_.empty()) return stageRoot_;
  // Inside the first folder on the way to root that exists: the file system of root, and
  // nothing new is made outside the stage before commit. Within it, root's path from there,
  // so that a staged path without the staging folder's name is the target's.
  const fs::path anchor = existingAncestor(root_);
  staging_ = makeStaging(anchor, root_, slot_);
  const fs::path rest = fs::path(root_).lexically_relative(anchor);
  stageRoot_ = staging_;
  if (!rest.empty() && rest != "." && *rest.begin() != "..") {
    stageRoot_ = (fs::path(staging_) / rest).string();
    std::error_code ec;
    fs::create_directories(stageRoot_, ec);
    if (ec) throw Error(root_ + ": cannot write in " + anchor.string() + " (" + ec.message() + ")");
  }
  return stageRoot_;
}

void OutputSet::checkTarget(const std::string& relative) const {
  limits::checkOutputFile(shown(relative));
}

std::string OutputSet::shown(const std::string& relative) const {
  return given_ ? (fs::path(root_) / relative).string() : relative;
}

std::string OutputSet::stage(const std::string& relative) {
  checkTarget(relative);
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
  for (auto it = fs::recursive_directory_iterator(stageRoot_, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file()) {
      const std::string r = fs::relative(it->path(), stageRoot_).string();
      // An unfinished temporary of a writer is not an output.
      if (fs::path(r).filename().string().rfind(".", 0) == 0) continue;
      if (seen.insert(r).second) rel.push_back(r);
    }
  rel.erase(std::remove_if(rel.begin(), rel.end(), [&](const std::string& r) { return !fs::is_regular_file(fs::path(stageRoot_) / r, ec); }),
            rel.end());

  // Every target checked first, and every file placed on its target's file system: the moves
  // below are renames within one file system, which fail only for reasons nobody can foresee.
  struct Move {
    fs::path from, to, backup;
    bool existed = false, linked = false, movedAway = false, moved = false;
  };
  std::vector<Move> moves;
  dev_t stageDev = 0;
  if (!deviceOf(staging_, stageDev)) throw Error(staging_ + ": the staging folder is gone (" + std::strerror(errno) + ")");
  for (const std::string& r : rel) {
    Move m;
    m.from = fs::path(stageRoot_) / r;
    m.to = fs::path(root_) / r;
    limits::checkOutputFile(shown(r));
    const fs::path anchor = existingAncestor(m.to.parent_path().empty() ? fs::path(".") : m.to.parent_path());
    dev_t dev = stageDev;
    if (!deviceOf(anchor, dev)) throw Error(m.to.string() + ": cannot reach " + anchor.string() + " (" + std::strerror(errno) + ")");
    if (dev != stageDev) {
      int slot = -1;
      const std::string there = makeStaging(anchor, m.to.string(), slot);
      extraStaging_.push_back(there);
      extraSlots_.push_back(slot);
      const fs::path copy = fs::path(there) / m.to.filename();
      fs::copy_file(m.from, copy, ec);
      if (ec) throw Error(m.to.string() + ": cannot copy the finished file to its file system (" + ec.message() + "); nothing was written");
      m.from = copy;
    }
    m.backup = m.from.parent_path() / (".old-" + std::to_string(moves.size()));
    moves.push_back(std::move(m));
  }
  // Folders the targets need, made now; removed again if the set does not go in.
  std::vector<fs::path> made;
  auto unmake = [&] {
    for (auto d = made.rbegin(); d != made.rend(); ++d) {
      std::error_code e;
      fs::remove(*d, e);  // only when empty
    }
  };
  for (const Move& m : moves) {
    std::vector<fs::path> missing;
    for (fs::path d = m.to.parent_path(); !d.empty() && !fs::exists(d, ec); d = d.parent_path()) missing.push_back(d);
    for (auto d = missing.rbegin(); d != missing.rend(); ++d) {
      if (!fs::create_directory(*d, ec) && ec) {
        unmake();
        throw Error(m.to.string() + ": cannot create " + d->string() + " (" + ec.message() + "); nothing was written");
      }
      made.push_back(*d);
    }
  }
  {
    fatal::Hold hold;  // no signal ends the process half way through the moves
    size_t i = 0;
    std::string why;
    for (; i < moves.size(); ++i) {
      Move& m = moves[i];
      m.existed = fs::exists(fs::symlink_status(m.to, ec));
      // The old file kept (a second name on its file system) until the whole set is in.
      if (m.existed) {
        if (link(m.to.c_str(), m.backup.c_str()) == 0) m.linked = true;
        else if (rename(m.to.c_str(), m.backup.c_str()) == 0) m.movedAway = true;
        else { why = std::strerror(errno); break; }
      }
      if (failAfter_ >= 0 && int(i) >= failAfter_) { why = "failure injected by a test"; break; }
      if (rename(m.from.c_str(), m.to.c_str()) != 0) { why = std::strerror(errno); break; }
      m.moved = true;
    }
    if (i < moves.size()) {
      // Put back what was replaced, newest first, and take away what was added.
      for (size_t j = i + 1; j-- > 0;) {
        const Move& m = moves[j];
        if (m.linked || m.movedAway) {
          if (m.moved || m.movedAway) rename(m.backup.c_str(), m.to.c_str());
        } else if (m.moved) {
          unlink(m.to.c_str());
        }
      }
      unmake();
      throw Error(moves[i].to.string() + ": cannot move the finished file into place (" + why + "); the outputs are as they were");
    }
    for (const Move& m : moves) done.push_back(m.to.string());
    committed_ = true;
  }
  return done;
}

}  // namespace shadelab
