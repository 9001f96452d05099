// References kept between bench runs: a reference at kReferenceQuality and its check at
// kCheckQuality on a lattice of pixels (render/job.h) for one environment, scene, technique, parameters and frame size, in a file
// named by a hash of all of those (and of the shadelab binary, so a rebuilt reference is never
// stale). Its files are read and written by report/reference_entry.h, as input like any other.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "core/diff.h"
#include "core/image.h"
#include "render/frame.h"
#include "report/reference_entry.h"

namespace shadelab::report {

// A key for the job's reference: its environment (path, size and time of the file, rotation,
// exposure), camera, object, lights, frame size, technique, parameters and the binary.
std::string referenceKey(const RenderJob& job);

// The job's reference at kReferenceQuality and its check at kCheckQuality on the lattice, from
// the cache in dir when it has them (cached = true); an exact technique's reference is its own
// twin (and its check the same image). precompute is called only when they are rendered.
CachedReference referenceFor(const RenderJob& job, const std::function<Precomputed()>& precompute, const std::string& dir,
                             bool& cached);
// The reference's own error: it against its check over the object's pixels on the lattice.
DiffStats referenceOwnError(const CachedReference& r, const PixelMask& objectMask, const DisplaySpec& display);

}  // namespace shadelab::report
