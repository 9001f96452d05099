// What the reference cache (reference_entry.h) and the precompute store (precompute_store.h) share:
// a folder of entries, each written whole or not at all and the least recently used removed past a
// bound, and a file's stamp for their keys.
#pragma once
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

namespace shadelab::report {

// "path:size:mtime": changes whenever the file does (its content is not read).
std::string fileStamp(const std::string& path);

// Writes dir/name through a partial file of this process renamed into place (concurrent runs each
// write their own; a killed run's partial is removed by the next one), then trims the folder. A
// target that exists and is not a regular file is left alone. Returns "" or why it was not kept.
std::string writeCacheEntry(const std::string& dir, const std::string& name, const std::function<void(std::ostream&)>& write,
                            const std::string& ext, std::uintmax_t maxBytes);

// The folder's entries ending in ext removed, oldest last use first, until they hold at most maxBytes.
void trimCacheFolder(const std::string& dir, const std::string& ext, std::uintmax_t maxBytes);

}  // namespace shadelab::report
