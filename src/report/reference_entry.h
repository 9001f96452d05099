// One reference-cache entry on disk (report/reference_cache.h keys and uses them). An entry is
// input like any other: its header (frame size, key) is checked against the job and against the
// file's size before anything is allocated, its values must be finite, and a FIFO or device is
// never opened. A damaged or foreign entry is discarded with one warning line (the reference is
// then rendered again); a missing one is a quiet miss. The folder is bounded (2 GiB): the least
// recently used entries go first. Core only (no GL): the fuzz harness reads entries too.
#pragma once
#include <optional>
#include <string>

#include "core/image.h"

namespace shadelab::report {

struct CachedReference {
  Image reference;     // at kReferenceQuality, every pixel
  Image check;         // at kCheckQuality, on the kCheckStride lattice (black elsewhere)
  double renderMs = 0; // the time both took when rendered (not when read)
};

// dir empty: no cache. width, height: the job's frame, which the entry must hold.
std::optional<CachedReference> readCachedReference(const std::string& dir, const std::string& key, int width, int height);
void writeCachedReference(const std::string& dir, const std::string& key, const CachedReference& r);  // best effort

}  // namespace shadelab::report
