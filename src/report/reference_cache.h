// References kept between bench runs: a reference at kReferenceQuality and its check at
// kCheckQuality on a lattice of pixels (render/job.h) for one environment, scene, technique, parameters and frame size, in a file
// named by a hash of all of those (and of the shadelab binary, so a rebuilt reference is never
// stale). A missing, foreign or damaged file is a miss: it is rendered again and rewritten.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "core/diff.h"
#include "core/image.h"
#include "render/frame.h"

namespace shadelab::report {

struct CachedReference {
  Image reference;     // at kReferenceQuality, every pixel
  Image check;         // at kCheckQuality, on the kCheckStride lattice (black elsewhere)
  double renderMs = 0; // the time both took when rendered (not when read)
};

// A key for the job's reference: its environment (path, size and time of the file, rotation,
// exposure), camera, object, lights, frame size, technique, parameters and the binary.
std::string referenceKey(const RenderJob& job);

// dir empty: no cache.
std::optional<CachedReference> readCachedReference(const std::string& dir, const std::string& key);
void writeCachedReference(const std::string& dir, const std::string& key, const CachedReference& r);  // best effort

// The job's reference at kReferenceQuality and its check at kCheckQuality on the lattice, from
// the cache in dir when it has them (cached = true); an exact technique's reference is its own
// twin (and its check the same image). precompute is called only when they are rendered.
CachedReference referenceFor(const RenderJob& job, const std::function<Precomputed()>& precompute, const std::string& dir,
                             bool& cached);
// The reference's own error: it against its check over the object's pixels on the lattice.
DiffStats referenceOwnError(const CachedReference& r, const PixelMask& objectMask, const DisplaySpec& display);

}  // namespace shadelab::report
