#include "report/reference_cache.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/timing.h"
#include "render/job.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'L', 'R', 'E', 'F', '0', '0', '2'};

std::string fileStamp(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec);
  std::ostringstream s;
  s << path << ":" << (ec ? 0 : size) << ":" << (ec ? 0 : time.time_since_epoch().count());
  return s.str();
}

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

void put(std::ostream& o, glm::vec3 v) { o << v.x << "," << v.y << "," << v.z << ";"; }

}  // namespace

std::string referenceKey(const RenderJob& job) {
  std::ostringstream s;
  s.precision(9);
  s << "v1|" << fileStamp("/proc/self/exe") << "|" << job.technique->name << "|";
  const Environment& e = *job.env;
  s << fileStamp(e.path) << "|" << e.rotationDeg << "|" << e.exposureEV << "|";
  if (e.rotationAxis != glm::vec3(0, 1, 0)) put(s, e.rotationAxis);  // keys of +Y turns unchanged
  put(s, job.camera.position), put(s, job.camera.target);
  s << job.camera.fovY << "|" << int(job.object.kind) << ";";
  put(s, job.object.center);
  s << job.object.radius << ";" << job.object.minorRadius << "|";
  for (const Light& l : shadedLights(job)) {
    s << lightKindName(l.kind) << ";";
    put(s, l.position), put(s, l.direction), put(s, l.emission), put(s, l.halfU), put(s, l.halfV);
    s << l.radius << ";" << l.twoSided << ";";
    for (glm::vec3 v : l.vertices) put(s, v);
    s << "|";
  }
  s << job.width << "x" << job.height << "|q" << kReferenceQuality << "," << kCheckQuality << "/" << kCheckStride << "|";
  for (const auto& [name, v] : job.params.all()) s << name << "=" << formatValue(v) << ";";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(s.str())));
  return std::string(job.technique->name) + "-" + hex;
}

std::optional<CachedReference> readCachedReference(const std::string& dir, const std::string& key) {
  if (dir.empty()) return std::nullopt;
  std::ifstream in(fs::path(dir) / (key + ".ref"), std::ios::binary);
  if (!in) return std::nullopt;
  char magic[8];
  int32_t wh[2];
  double ms = 0;
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0 || !in.read(reinterpret_cast<char*>(wh), sizeof wh) ||
      !in.read(reinterpret_cast<char*>(&ms), sizeof ms) || wh[0] <= 0 || wh[1] <= 0 || wh[0] > 16384 || wh[1] > 16384)
    return std::nullopt;
  CachedReference r{Image(wh[0], wh[1]), Image(wh[0], wh[1]), ms};
  for (Image* img : {&r.reference, &r.check})
    if (!in.read(reinterpret_cast<char*>(img->pixels.data()), std::streamsize(img->pixels.size() * sizeof(glm::vec3))))
      return std::nullopt;
  return r;
}

void writeCachedReference(const std::string& dir, const std::string& key, const CachedReference& r) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path target = fs::path(dir) / (key + ".ref"), partial = fs::path(dir) / ("." + key + ".partial." + std::to_string(getpid()));  // concurrent runs
  {
    std::ofstream out(partial, std::ios::binary);
    const int32_t wh[2] = {r.reference.width, r.reference.height};
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(wh), sizeof wh);
    out.write(reinterpret_cast<const char*>(&r.renderMs), sizeof r.renderMs);
    for (const Image* img : {&r.reference, &r.check})
      out.write(reinterpret_cast<const char*>(img->pixels.data()), std::streamsize(img->pixels.size() * sizeof(glm::vec3)));
    if (!out) {
      fs::remove(partial, ec);
      return;
    }
  }
  fs::rename(partial, target, ec);  // whole or not at all
}

CachedReference referenceFor(const RenderJob& base, const std::function<Precomputed()>& precompute, const std::string& cacheDir,
                             bool& cached) {
  RenderJob job = base;
  const bool exact = job.technique->reference == nullptr;
  const std::string key = referenceKey(job);
  if (auto hit = readCachedReference(cacheDir, key); hit && hit->reference.width == job.width && hit->reference.height == job.height) {
    cached = true;
    return *hit;
  }
  cached = false;
  const double t0 = wallMs();
  const Precomputed pre = precompute();
  CachedReference r;
  job.referenceQuality = kReferenceQuality;
  r.reference = renderCpu(job, pre, !exact);
  if (exact) {
    r.check = r.reference;
  } else {
    job.referenceQuality = kCheckQuality;
    r.check = renderCpuLattice(job, pre, true, kCheckStride);
  }
  r.renderMs = wallMs() - t0;
  writeCachedReference(cacheDir, key, r);
  return r;
}

DiffStats referenceOwnError(const CachedReference& r, const PixelMask& objectMask, const DisplaySpec& display) {
  const PixelMask checked = onLattice(objectMask, kCheckStride);
  return diffImages(r.reference, r.check, DiffOptions{&checked, display});
}

}  // namespace shadelab::report
