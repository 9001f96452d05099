#include "report/reference_cache.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "config/config_keys.h"
#include "core/timing.h"
#include "report/cache_folder.h"
#include "render/job.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {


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
  s << "v3|" << fileStamp("/proc/self/exe") << "|" << job.technique->name << "|";
  // The config's own keys as the job holds them, each by its row (config/config_keys.cpp), a
  // file by its size and time so that an edited one is rendered again.
  const JobScene scene = jobScene(job);
  for (const ConfigKey& k : configKeys()) {
    if (!k.jobValue) continue;
    const std::string v = k.jobValue(scene);
    s << k.key << "=" << (k.type == ConfigKeyType::Path ? fileStamp(v) : v) << ";";
  }
  s << "|";
  // Each light by its kind's parameters (the rest of it is derived from them) and its emission.
  for (const Light& l : shadedLights(job)) {
    s << lightKindName(l.kind) << ";";
    for (const LightParam& p : lightKindSpec(l.kind).params) {
      s << p.name << "=";
      if (p.type == LightParam::Type::Points)
        for (glm::vec3 v : l.vertices) put(s, v);
      else if (p.type == LightParam::Type::Flag) s << p.flag(l) << ";";
      else {
        for (int i = 0; i < p.floatCount(); ++i) s << p.floats(l)[i] << ",";
        s << ";";
      }
    }
    put(s, l.emission);
    s << "|";
  }
  s << "q" << kReferenceQuality << "," << kCheckQuality << "/" << kCheckStride << "|";
  for (const auto& [name, v] : job.params.all()) s << name << "=" << formatValue(v) << ";";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(s.str())));
  return std::string(job.technique->name) + "-" + hex;
}

CachedReference referenceFor(const RenderJob& base, const std::function<Precomputed()>& precompute, const std::string& cacheDir,
                             bool& cached) {
  RenderJob job = base;
  const bool exact = job.technique->reference == nullptr;
  const std::string key = referenceKey(job);
  if (auto hit = readCachedReference(cacheDir, key, job.width, job.height)) {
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
