#include "report/cache_folder.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/fatal_signals.h"
#include "core/output_set.h"

namespace shadelab::report {
namespace fs = std::filesystem;

std::string fileStamp(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec);
  std::ostringstream s;
  s << path << ":" << (ec ? 0 : size) << ":" << (ec ? 0 : time.time_since_epoch().count());
  return s.str();
}

void trimCacheFolder(const std::string& dir, const std::string& ext, std::uintmax_t maxBytes) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> entries;
  std::uintmax_t total = 0;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (it->path().extension() != ext || !it->is_regular_file(ec)) continue;
    total += it->file_size(ec);
    entries.emplace_back(it->last_write_time(ec), it->path());
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& [t, p] : entries) {
    if (total <= maxBytes) break;
    const std::uintmax_t n = fs::file_size(p, ec);
    if (fs::remove(p, ec)) total -= std::min(total, n);
  }
}

std::string writeCacheEntry(const std::string& dir, const std::string& name, const std::function<void(std::ostream&)>& write,
                            const std::string& ext, std::uintmax_t maxBytes) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  removeStaleTemporaries(dir);  // what a killed run left
  const fs::path target = fs::path(dir) / name, partial = fs::path(dir) / ("." + name + ".partial." + std::to_string(getpid()));
  if (fs::symlink_status(target, ec).type() != fs::file_type::not_found && !fs::is_regular_file(fs::symlink_status(target, ec)))
    return "";
  const int slot = fatal::watchPath(partial.string());
  bool written = false;
  {
    std::ofstream out(partial, std::ios::binary);
    write(out);
    out.close();
    written = bool(out);
  }
  const int err = errno;
  if (written) fs::rename(partial, target, ec);  // whole or not at all
  std::string why = !written ? std::strerror(err) : ec ? ec.message() : "";
  fs::remove(partial, ec);
  fatal::unwatchPath(slot);
  trimCacheFolder(dir, ext, maxBytes);
  return why;
}

}  // namespace shadelab::report
