#include "report/reference_entry.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/fatal_signals.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "report/cache_folder.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'L', 'R', 'E', 'F', '0', '0', '3'};
// The folder's bound: a default bench (3 environments, 192x108) keeps ~40 MB of references;
// every rebuilt binary makes a new set (the key holds the binary), so old ones are dropped.
constexpr std::uintmax_t kMaxCacheBytes = limits::kMaxReferenceCacheBytes;

// An entry: magic, int32 width and height, double render ms, uint32 key length, the key, then
// the reference and its check as float RGB, row by row.
size_t entryBytes(int w, int h, size_t keyLength) {
  return sizeof kMagic + 2 * sizeof(int32_t) + sizeof(double) + sizeof(uint32_t) + keyLength + 2 * size_t(w) * size_t(h) * 3 * sizeof(float);
}

// One line, once a run for each entry: what was wrong with it, and that it is rendered again.
void discard(const fs::path& file, const std::string& why) {
  std::fprintf(stderr, "warning: %s: %s; discarded, the reference is rendered again\n", file.c_str(), why.c_str());
  std::error_code ec;
  fs::remove(file, ec);
}


}  // namespace

std::optional<CachedReference> readCachedReference(const std::string& dir, const std::string& key, int width, int height) {
  if (dir.empty()) return std::nullopt;
  const fs::path file = fs::path(dir) / (key + ".ref");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (st.type() == fs::file_type::not_found) return std::nullopt;
  // A FIFO or a device would block or never end: not opened.
  if (st.type() != fs::file_type::regular) {
    discard(file, "not a regular file");
    return std::nullopt;
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  char magic[8];
  int32_t wh[2];
  double ms = 0;
  uint32_t keyLength = 0;
  if (ec || !in || !in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) {
    discard(file, "not a reference-cache entry of this version");
    return std::nullopt;
  }
  if (!in.read(reinterpret_cast<char*>(wh), sizeof wh) || !in.read(reinterpret_cast<char*>(&ms), sizeof ms) ||
      !in.read(reinterpret_cast<char*>(&keyLength), sizeof keyLength)) {
    discard(file, "truncated header");
    return std::nullopt;
  }
  // Everything the header claims is checked against the job and the file's size before a pixel
  // is allocated.
  if (keyLength != key.size()) {
    discard(file, "it claims another key");
    return std::nullopt;
  }
  if (wh[0] != width || wh[1] != height) {
    discard(file, "its header (" + std::to_string(wh[0]) + "x" + std::to_string(wh[1]) + ") does not match the job (" +
                      std::to_string(width) + "x" + std::to_string(height) + ")");
    return std::nullopt;
  }
  if (size != entryBytes(width, height, keyLength)) {
    discard(file, std::to_string(size) + " bytes where its header means " + std::to_string(entryBytes(width, height, keyLength)));
    return std::nullopt;
  }
  std::string claimed(keyLength, '\0');
  if (!in.read(claimed.data(), std::streamsize(keyLength)) || claimed != key) {
    discard(file, "it claims another key");
    return std::nullopt;
  }
  if (!std::isfinite(ms) || ms < 0) {
    discard(file, "a non-finite render time");
    return std::nullopt;
  }
  CachedReference r{Image(width, height), Image(width, height), ms};
  for (Image* img : {&r.reference, &r.check})
    if (!in.read(reinterpret_cast<char*>(img->pixels.data()), std::streamsize(img->pixels.size() * sizeof(glm::vec3)))) {
      discard(file, "truncated pixels");
      return std::nullopt;
    }
  for (const Image* img : {&r.reference, &r.check})
    for (const glm::vec3& p : img->pixels)
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        discard(file, "a non-finite pixel");
        return std::nullopt;
      }
  fs::last_write_time(file, fs::file_time_type::clock::now(), ec);  // its last use, for the folder's trim (cache_folder.h)
  return r;
}

void writeCachedReference(const std::string& dir, const std::string& key, const CachedReference& r) {
  if (dir.empty()) return;
  const std::string why = writeCacheEntry(dir, key + ".ref", [&](std::ostream& out) {
    const int32_t wh[2] = {r.reference.width, r.reference.height};
    const uint32_t keyLength = uint32_t(key.size());
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(wh), sizeof wh);
    out.write(reinterpret_cast<const char*>(&r.renderMs), sizeof r.renderMs);
    out.write(reinterpret_cast<const char*>(&keyLength), sizeof keyLength);
    out.write(key.data(), std::streamsize(key.size()));
    for (const Image* img : {&r.reference, &r.check})
      out.write(reinterpret_cast<const char*>(img->pixels.data()), std::streamsize(img->pixels.size() * sizeof(glm::vec3)));
  }, ".ref", kMaxCacheBytes);
  static bool warned = false;  // best effort: one line a run
  if (!why.empty() && !warned)
    std::fprintf(stderr, "warning: %s: cannot keep the reference there (%s); it is rendered again next run\n", dir.c_str(), why.c_str());
  warned = warned || !why.empty();
}

}  // namespace shadelab::report
