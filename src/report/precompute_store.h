// Precomputes kept between runs and shared between processes (the user's cache folder, the
// tests' one folder: precomputeCacheDir): a technique's Precomputed and the time it took, in a file named by a hash
// of everything that decides it: the technique, the values its precompute reads
// (Technique::precomputeKey), the environment's content (its map's texels, rotation, exposure,
// band limit) and the shadelab binary (so a changed precompute never reads an old entry). An
// entry is input like any other: its size, checksum and every value are checked before use; a
// damaged one is one warning line and is made again, never trusted. The folder is bounded (2 GiB,
// least recently used first). Precomputes that hold a non-finite value are not kept. A part that
// precomputes share (Technique::precomputeShared) is an entry of its own, keyed the same way by
// its part key.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "render/frame.h"

namespace shadelab::report {

// The environment as a precompute sees it: its map's texels (every level's size and level 0's
// values), wrap, rotation, exposure and grid error, as a hash.
std::string environmentContentKey(const Environment& env);
// The job's key: technique, precomputeKey(params), environmentContentKey and the binary.
std::string precomputeEntryKey(const RenderJob& job, const std::string& envKey);

// dir empty: no store. A missing entry is a quiet miss; a bad one a warning and a miss, as is
// one whose values `check` refuses (it says why; "" where they are what the key's maker gives).
std::optional<PrecomputeCache::Made> readStoredPrecompute(const std::string& dir, const std::string& key,
                                                          const PartCheck& check = {});
void writeStoredPrecompute(const std::string& dir, const std::string& key, const PrecomputeCache::Made& m);  // best effort

// The key a shared part (PrecomputeParts) of the job's precompute is kept under.
std::string precomputePartKey(const RenderJob& job, const std::string& envKey, const std::string& part);

// The checksum an entry carries of its values (32 hex characters).
std::string storeChecksum(const std::string& payload);

// The store a command uses: each environment's content key made once.
class PrecomputeStore {
 public:
  explicit PrecomputeStore(std::string dir) : dir_(std::move(dir)) {}
  // The job's precompute from the folder, else made (and its time taken) and kept there.
  // beforeMaking, when given, runs once before a precompute is made and timed (not before a
  // read): a caller with work of its own in flight ends it there, so that the time is the
  // precompute's alone.
  PrecomputeCache::Made get(const RenderJob& job, const std::function<void()>& beforeMaking = {});
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::map<const Environment*, std::string> envKeys_;
};

// The one folder every command keeps precomputes in (render, compare, eval, bench, advise, so that what
// `render` made `bench` reads): flag when given, else $SHADELAB_PRECOMPUTE_CACHE when set, else
// $XDG_CACHE_HOME/shadelab/precompute-cache, else $HOME/.cache/shadelab/precompute-cache ("" where
// neither is set: none).
std::string precomputeCacheDir(const std::string& flag = "");

}  // namespace shadelab::report
