#include "report/precompute_store.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/fatal_signals.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "report/cache_folder.h"
#include "core/timing.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'L', 'P', 'R', 'E', '0', '0', '1'};
constexpr std::uintmax_t kMaxStoreBytes = limits::kMaxReferenceCacheBytes;  // bounded as the reference cache is
constexpr const char* kExt = ".pre";

// Two 64-bit lanes over 8-byte words (a content key and a checksum, not a defence against
// forgery: an entry is checked value by value as well).
struct Hash {
  uint64_t a = 0x9e3779b97f4a7c15ull, b = 0xc2b2ae3d27d4eb4full;
  static uint64_t mix(uint64_t x) {
    x ^= x >> 33, x *= 0xff51afd7ed558ccdull, x ^= x >> 33, x *= 0xc4ceb9fe1a85ec53ull;
    return x ^ (x >> 33);
  }
  void word(uint64_t w) {
    a = (a ^ mix(w)) * 0x100000001b3ull;
    b = ((b << 31) | (b >> 33)) ^ (w * 0x87c37b91114253d5ull);
  }
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      uint64_t w;
      std::memcpy(&w, p + i, 8);
      word(w);
    }
    uint64_t tail = n;  // the length, and what is left
    for (; i < n; ++i) tail = (tail << 8) | p[i];
    word(tail);
  }
  std::string hex() const {
    char s[33];
    std::snprintf(s, sizeof s, "%016llx%016llx", static_cast<unsigned long long>(mix(a)), static_cast<unsigned long long>(mix(b ^ a)));
    return s;
  }
};


// ---- the payload: the Precomputed, field by field ------------------------------------------
struct Writer {
  std::string out;
  template <class T>
  void put(const T& v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void text(const std::string& s) { put(uint32_t(s.size())), out += s; }
  void image(const Image& im) {
    put(int32_t(im.width)), put(int32_t(im.height));
    out.append(reinterpret_cast<const char*>(im.pixels.data()), im.pixels.size() * sizeof(glm::vec3));
  }
  void texture(const Texture2D& t) {
    put(uint8_t(t.wrapS)), put(uint8_t(t.wrapT)), put(uint8_t(t.format)), put(uint32_t(t.levels.size()));
    for (const Image& l : t.levels) image(l);
  }
};

// Every count and size is checked against what is left before anything is allocated; every
// value must be finite. A failure says what was wrong (the entry is then discarded).
struct Reader {
  const char* p;
  size_t left;
  std::string why;
  bool fail(const std::string& w) {
    if (why.empty()) why = w;
    return false;
  }
  template <class T>
  bool get(T& v) {
    if (left < sizeof v) return fail("cut short");
    std::memcpy(&v, p, sizeof v), p += sizeof v, left -= sizeof v;
    return true;
  }
  bool text(std::string& s) {
    uint32_t n = 0;
    if (!get(n)) return false;
    if (n > left || n > 4096) return fail("a name longer than the entry");
    s.assign(p, n), p += n, left -= n;
    return true;
  }
  bool finite(const float* f, size_t n) {
    for (size_t i = 0; i < n; ++i)
      if (!std::isfinite(f[i])) return fail("a non-finite value");
    return true;
  }
  bool count(uint32_t& n, size_t each) {
    if (!get(n)) return false;
    if (size_t(n) > left / std::max<size_t>(each, 1)) return fail("a count larger than the entry");
    return true;
  }
  bool image(Image& im) {
    int32_t w = 0, h = 0;
    if (!get(w) || !get(h)) return false;
    if (w < 1 || h < 1 || w > limits::kMaxFrameSide * 8 || h > limits::kMaxFrameSide * 8) return fail("an image of impossible size");
    const size_t bytes = size_t(w) * size_t(h) * sizeof(glm::vec3);
    if (bytes > left) return fail("an image larger than the entry");
    im = Image(w, h);
    std::memcpy(im.pixels.data(), p, bytes), p += bytes, left -= bytes;
    return finite(reinterpret_cast<const float*>(im.pixels.data()), im.pixels.size() * 3);
  }
  bool texture(Texture2D& t) {
    uint8_t s = 0, tt = 0, f = 0;
    uint32_t n = 0;
    if (!get(s) || !get(tt) || !get(f) || !count(n, 8)) return false;
    if (s > 1 || tt > 1 || f > 1 || n < 1 || n > 32) return fail("a texture of unknown kind");
    t.wrapS = Wrap(s), t.wrapT = Wrap(tt), t.format = TexelFormat(f);
    t.levels.resize(n);
    for (Image& l : t.levels)
      if (!image(l)) return false;
    return true;
  }
};

std::string payloadOf(const PrecomputeCache::Made& m) {
  const Precomputed& pre = m.pre;
  Writer w;
  w.put(m.ms);
  w.put(uint32_t(pre.textures.size()));
  for (const auto& [name, t] : pre.textures) w.text(name), w.texture(t);
  w.put(uint32_t(pre.cubes.size()));
  for (const auto& [name, c] : pre.cubes) {
    w.text(name), w.put(uint32_t(c.faces.size()));
    for (const Texture2D& f : c.faces) w.texture(f);
  }
  w.put(uint32_t(pre.vec3s.size()));
  for (const auto& [name, v] : pre.vec3s) w.text(name), w.put(v);
  w.put(uint32_t(pre.floats.size()));
  for (const auto& [name, v] : pre.floats) w.text(name), w.put(v);
  w.put(uint32_t(pre.vec3Arrays.size()));
  for (const auto& [name, a] : pre.vec3Arrays) {
    w.text(name), w.put(uint32_t(a.size()));
    w.out.append(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(glm::vec3));
  }
  w.put(uint32_t(pre.derived.size()));
  for (const std::string& name : pre.derived) w.text(name);
  return w.out;
}

bool parsePayload(Reader& r, PrecomputeCache::Made& m) {
  Precomputed& pre = m.pre;
  uint32_t n = 0;
  std::string name;
  if (!r.get(m.ms)) return false;
  if (!std::isfinite(m.ms) || m.ms < 0) return r.fail("a non-finite precompute time");
  if (!r.count(n, 4)) return false;
  for (uint32_t i = 0; i < n; ++i)
    if (!r.text(name) || !r.texture(pre.textures[name])) return false;
  if (!r.count(n, 4)) return false;
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t faces = 0;
    if (!r.text(name) || !r.get(faces)) return false;
    if (faces != 6) return r.fail("a cube without six faces");
    CubeTexture& c = pre.cubes[name];
    c.faces.resize(6);
    for (Texture2D& f : c.faces)
      if (!r.texture(f)) return false;
  }
  if (!r.count(n, 4 + sizeof(glm::vec3))) return false;
  for (uint32_t i = 0; i < n; ++i) {
    glm::vec3 v;
    if (!r.text(name) || !r.get(v) || !r.finite(&v.x, 3)) return false;
    pre.vec3s[name] = v;
  }
  if (!r.count(n, 4 + sizeof(float))) return false;
  for (uint32_t i = 0; i < n; ++i) {
    float v;
    if (!r.text(name) || !r.get(v) || !r.finite(&v, 1)) return false;
    pre.floats[name] = v;
  }
  if (!r.count(n, 8)) return false;
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t k = 0;
    if (!r.text(name) || !r.count(k, sizeof(glm::vec3))) return false;
    std::vector<glm::vec3>& a = pre.vec3Arrays[name];
    a.resize(k);
    if (k > 0) std::memcpy(a.data(), r.p, k * sizeof(glm::vec3));
    r.p += k * sizeof(glm::vec3), r.left -= k * sizeof(glm::vec3);
    if (!r.finite(reinterpret_cast<const float*>(a.data()), a.size() * 3)) return false;
  }
  if (!r.count(n, 4)) return false;
  for (uint32_t i = 0; i < n; ++i) {
    if (!r.text(name)) return false;
    pre.derived.insert(name);
  }
  if (r.left != 0) return r.fail("bytes after its values");
  return true;
}

bool allFinite(const std::string& payload) {
  // Every value is a float (or the leading double time): scanning the parsed form is simpler.
  Reader r{payload.data(), payload.size(), ""};
  PrecomputeCache::Made m;
  return parsePayload(r, m);
}

void discard(const fs::path& file, const std::string& why) {
  std::fprintf(stderr, "warning: %s: %s; discarded, the precompute is made again\n", file.c_str(), why.c_str());
  std::error_code ec;
  fs::remove(file, ec);
}

PrecomputeCache::Made timedPrecompute(const RenderJob& job) {
  const double t0 = wallMs();
  Precomputed pre = precomputeFor(job);
  return {std::move(pre), wallMs() - t0};
}


// The entry: magic, uint32 key length, the key, uint64 payload length, the payload's hash (32
// hex characters), the payload.
constexpr size_t kHashChars = 32;

}  // namespace

std::string storeChecksum(const std::string& payload) {
  Hash h;
  h.bytes(payload.data(), payload.size());
  return h.hex();
}

std::string environmentContentKey(const Environment& env) {
  Hash h;
  const Texture2D& m = env.map;
  h.word(uint64_t(m.levels.size()));
  for (const Image& l : m.levels) h.word((uint64_t(uint32_t(l.width)) << 32) | uint32_t(l.height));
  if (!m.levels.empty()) h.bytes(m.levels[0].pixels.data(), m.levels[0].pixels.size() * sizeof(glm::vec3));
  h.word((uint64_t(m.wrapS) << 16) | (uint64_t(m.wrapT) << 8) | uint64_t(m.format));
  h.bytes(&env.envFromWorld, sizeof env.envFromWorld);
  const float f[5] = {env.rotationDeg, env.exposureEV, env.rotationAxis.x, env.rotationAxis.y, env.rotationAxis.z};
  h.bytes(f, sizeof f);
  h.bytes(&env.gridError, sizeof env.gridError);
  return h.hex();
}

std::string precomputeEntryKey(const RenderJob& job, const std::string& envKey) {
  return "p1|" + fileStamp("/proc/self/exe") + "|" + job.technique->name + "|" + job.technique->precomputeKey(job.params) + "|" +
         envKey;
}

std::string precomputePartKey(const RenderJob& job, const std::string& envKey, const std::string& part) {
  return "q1|" + fileStamp("/proc/self/exe") + "|" + job.technique->name + "|" + part + "|" + envKey;
}

std::optional<PrecomputeCache::Made> readStoredPrecompute(const std::string& dir, const std::string& key, const PartCheck& check) {
  if (dir.empty()) return std::nullopt;
  Hash kh;
  kh.bytes(key.data(), key.size());
  const fs::path file = fs::path(dir) / (kh.hex() + kExt);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (st.type() == fs::file_type::not_found) return std::nullopt;
  if (st.type() != fs::file_type::regular) {  // a FIFO or a device would block or never end
    discard(file, "not a regular file");
    return std::nullopt;
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  const size_t header = sizeof kMagic + sizeof(uint32_t) + key.size() + sizeof(uint64_t) + kHashChars;
  if (ec || size < sizeof kMagic) {
    discard(file, "not a precompute-cache entry of this version");
    return std::nullopt;
  }
  if (size > kMaxStoreBytes) {
    discard(file, std::to_string(size) + " bytes, over the folder's bound");
    return std::nullopt;
  }
  std::string bytes(size, '\0');
  {
    std::ifstream in(file, std::ios::binary);
    if (!in || !in.read(bytes.data(), std::streamsize(size))) {
      discard(file, "unreadable");
      return std::nullopt;
    }
  }
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    discard(file, "not a precompute-cache entry of this version");
    return std::nullopt;
  }
  Reader r{bytes.data() + sizeof kMagic, bytes.size() - sizeof kMagic, ""};
  uint32_t keyLength = 0;
  if (!r.get(keyLength) || keyLength != key.size() || r.left < keyLength || std::string(r.p, keyLength) != key) {
    discard(file, "it claims another key");
    return std::nullopt;
  }
  r.p += keyLength, r.left -= keyLength;
  uint64_t payloadBytes = 0;
  if (!r.get(payloadBytes) || r.left < kHashChars) {
    discard(file, "truncated header");
    return std::nullopt;
  }
  if (payloadBytes > size || size != header + payloadBytes) {
    discard(file, std::to_string(size) + " bytes where its header means " +
                      (payloadBytes > size ? "more" : std::to_string(header + payloadBytes)));
    return std::nullopt;
  }
  const std::string claimed(r.p, kHashChars);
  r.p += kHashChars, r.left -= kHashChars;
  Hash ph;
  ph.bytes(r.p, r.left);
  if (ph.hex() != claimed) {
    discard(file, "its checksum does not match its values");
    return std::nullopt;
  }
  PrecomputeCache::Made m;
  if (!parsePayload(r, m)) {
    discard(file, r.why);
    return std::nullopt;
  }
  if (const std::string why = check ? check(m.pre) : ""; !why.empty()) {
    discard(file, why);
    return std::nullopt;
  }
  fs::last_write_time(file, fs::file_time_type::clock::now(), ec);  // its last use, for the folder's trim (cache_folder.h)
  return m;
}

void writeStoredPrecompute(const std::string& dir, const std::string& key, const PrecomputeCache::Made& m) {
  if (dir.empty()) return;
  const std::string payload = payloadOf(m);
  if (!allFinite(payload)) return;  // not kept: a read would refuse it
  Hash kh, ph;
  kh.bytes(key.data(), key.size());
  ph.bytes(payload.data(), payload.size());
  const std::string why = writeCacheEntry(dir, kh.hex() + kExt, [&](std::ostream& out) {
    const uint32_t keyLength = uint32_t(key.size());
    const uint64_t payloadBytes = payload.size();
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&keyLength), sizeof keyLength);
    out.write(key.data(), std::streamsize(key.size()));
    out.write(reinterpret_cast<const char*>(&payloadBytes), sizeof payloadBytes);
    out.write(ph.hex().data(), kHashChars);
    out.write(payload.data(), std::streamsize(payload.size()));
  }, kExt, kMaxStoreBytes);
  static bool warned = false;  // best effort: one line a run
  if (!why.empty() && !warned)
    std::fprintf(stderr, "warning: %s: cannot keep the precompute there (%s); it is made again next run\n", dir.c_str(), why.c_str());
  warned = warned || !why.empty();
}

PrecomputeCache::Made PrecomputeStore::get(const RenderJob& job, const std::function<void()>& beforeMaking) {
  if (!job.technique->precompute) return timedPrecompute(job);  // nothing to make
  if (dir_.empty()) {
    if (beforeMaking) beforeMaking();
    return timedPrecompute(job);
  }
  auto it = envKeys_.find(job.env);
  if (it == envKeys_.end()) it = envKeys_.emplace(job.env, environmentContentKey(*job.env)).first;
  const std::string key = precomputeEntryKey(job, it->second);
  if (auto hit = readStoredPrecompute(dir_, key)) {
    hit->pre.technique = job.technique->name;
    return std::move(*hit);
  }
  if (beforeMaking) beforeMaking();
  // Its shared parts are kept beside it, each with the time it took when made. The precompute's
  // time is what it costs to make: its own, with each part's time when made (a part read back
  // costs a read here, not what it costs), the store's reads and writes left out.
  double storeMs = 0, partsMadeMs = 0;
  const PrecomputeParts parts = [&](const std::string& part, const std::function<Precomputed()>& make, const PartCheck& check) {
    const std::string partKey = precomputePartKey(job, it->second, part);
    const double t0 = wallMs();
    if (auto hit = readStoredPrecompute(dir_, partKey, check)) {
      storeMs += wallMs() - t0;
      partsMadeMs += hit->ms;
      return std::move(hit->pre);
    }
    PrecomputeCache::Made made{make(), 0.0};
    made.ms = wallMs() - t0;
    const double t1 = wallMs();
    writeStoredPrecompute(dir_, partKey, made);
    storeMs += wallMs() - t1;
    return std::move(made.pre);
  };
  const double t0 = wallMs();
  Precomputed pre = job.technique->prepare(*job.env, job.params, &parts);
  PrecomputeCache::Made m{std::move(pre), wallMs() - t0 - storeMs + partsMadeMs};
  writeStoredPrecompute(dir_, key, m);
  return m;
}

std::string precomputeCacheDir(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* e = std::getenv("SHADELAB_PRECOMPUTE_CACHE"); e && *e) return e;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return (fs::path(x) / "shadelab" / "precompute-cache").string();
  if (const char* h = std::getenv("HOME"); h && *h) return (fs::path(h) / ".cache" / "shadelab" / "precompute-cache").string();
  return "";
}

}  // namespace shadelab::report
