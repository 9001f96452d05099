#include "report/sweep.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <type_traits>
#include <variant>

#include "core/diff.h"
#include "core/error.h"
#include "core/timing.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
#include "report/precompute_store.h"
#include "report/reference_cache.h"
#include "scene/band_limit.h"
#include "scene/environment.h"

namespace shadelab::report {

std::vector<SweepCase> sweepCases(const Technique& t, const ParamValues& base) {
  std::vector<SweepCase> cases = {{&t, base, "", ""}};
  for (const ParamSpec& p : t.params)
    for (const ParamValue& v : p.sweep) {
      ParamValues pv = base;
      pv.set(p.name, v);
      std::string value = formatValue(p, v), also;
      for (const auto& [name, w] : p.sweepWith) {
        pv.set(name, w);
        also += (also.empty() ? "" : ", ") + name + "=" + formatValue(*t.param(name), w);
      }
      if (pv.all() == base.all()) continue;  // the defaults case covers it
      cases.push_back({&t, pv, p.name, also.empty() ? value : value + " (" + also + ")", p.sweepChangesReference});
    }
  return cases;
}

std::vector<SweepCase> sweepGrid(const Technique& t, const ParamValues& base, const std::string& a, const std::string& b) {
  auto values = [&](const std::string& name) {
    const ParamSpec* p = t.param(name);
    if (!p) throw Error(t.name + " has no parameter '" + name + "' to sweep");
    std::vector<ParamValue> v = {base.all().at(name)};
    for (const ParamValue& x : p->sweep)
      if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
    // In increasing order (a colour or direction keeps the registry's order).
    auto key = [](const ParamValue& x) {
      return std::visit([](const auto& y) -> double {
        if constexpr (std::is_arithmetic_v<std::decay_t<decltype(y)>>) return double(y);
        else return 0.0;
      }, x);
    };
    std::stable_sort(v.begin(), v.end(), [&](const ParamValue& l, const ParamValue& r) { return key(l) < key(r); });
    return std::pair{p, v};
  };
  const auto [pa, va] = values(a);
  const auto [pb, vb] = values(b);
  std::vector<SweepCase> cases;
  for (const ParamValue& x : va)
    for (const ParamValue& y : vb) {
      ParamValues pv = base;
      pv.set(a, x), pv.set(b, y);
      cases.push_back({&t, pv, a + "," + b, formatValue(*pa, x) + "," + formatValue(*pb, y),
                       pa->sweepChangesReference || pb->sweepChangesReference});
    }
  return cases;
}

std::string SweepCase::label() const {
  if (param.empty()) return "defaults";
  const size_t ca = param.find(','), cb = value.find(',');
  if (ca == std::string::npos || cb == std::string::npos) return param + "=" + value;
  return param.substr(0, ca) + "=" + value.substr(0, cb) + " " + param.substr(ca + 1) + "=" + value.substr(cb + 1);
}

double frameMs(const Measurement& m) {
  if (m.frameMsOsmesa >= 0) return m.frameMsOsmesa;
  if (m.frameMsEgl >= 0) return m.frameMsEgl;
  return m.cpuMs;
}

double totalMs(const Measurement& m) { return std::max(m.precomputeMs, 0.0) + frameMs(m); }

double errorOf(const Measurement& m, const std::string& metric) {
  if (metric == "rel_rmse") return m.relRmse;
  if (metric == "display_rmse") return m.displayRmse;
  throw Error("error measure '" + metric + "': expected rel_rmse or display_rmse");
}

std::vector<size_t> paretoFront(const std::vector<Measurement>& rows, bool byMemory, const std::string& metric) {
  std::vector<size_t> front;
  auto cost = [&](const Measurement& m) { return byMemory ? double(m.bytes) : totalMs(m); };
  auto err = [&](size_t i) { return errorOf(rows[i], metric); };
  for (size_t i = 0; i < rows.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < rows.size() && !dominated; ++j)
      dominated = j != i && cost(rows[j]) <= cost(rows[i]) && err(j) <= err(i) &&
                  (cost(rows[j]) < cost(rows[i]) || err(j) < err(i));
    if (!dominated) front.push_back(i);
  }
  return front;
}

namespace {
// Times a part of the sweep into the progress line's summary ("references 2m10s (48%)").
struct Part {
  ProgressLine* line;
  const char* name;
  double t0 = wallMs();
  Part(ProgressLine* l, const char* n) : line(l), name(n) {}
  Part(const Part&) = delete;
  Part& operator=(const Part&) = delete;
  ~Part() {
    if (line) line->spend(name, (wallMs() - t0) / 1000.0);
  }
};
}  // namespace

std::vector<Measurement> runSweep(const LabConfig& c, const SweepOptions& o,
                                  const std::function<void(size_t, size_t, const std::string&)>& progress,
                                  const std::function<void(const Measurement&, const CaseImages&)>& onCase) {
  std::vector<const Technique*> ts;
  if (o.techniques.empty())
    for (const Technique& t : techniques()) ts.push_back(&t);
  else
    for (const std::string& n : o.techniques) ts.push_back(&findTechnique(n));
  ts.erase(std::remove_if(ts.begin(), ts.end(),
                          [&](const Technique* t) {
                            if (t->lights.kinds.empty() || !t->lights.filter(c.lights).empty()) return false;
                            std::string kinds;
                            for (LightKind k : t->lights.kinds) kinds += std::string(kinds.empty() ? "" : " or ") + lightKindName(k);
                            if (o.unmeasured) o.unmeasured->push_back({t->name, "the config has no " + kinds + " light of non-zero size"});
                            return true;
                          }),
           ts.end());
  // Every environment is read (and refused) before anything is measured.
  std::vector<Environment> envs;
  {
    Part loading(o.progressLine, "environments");
    for (const std::string& e : o.envs) {
      EnvironmentSettings s = c.environment;  // rotation, exposure and band limit of the config
      s.file = e;
      envs.push_back(loadEnvironment(s));
    }
  }
  std::vector<std::unique_ptr<GlRenderer>> gls;
  for (const std::string& b : o.backends) gls.push_back(std::make_unique<GlRenderer>(b));

  size_t total = 0;
  for (const Technique* t : ts) total += sweepCases(*t, c.params.at(t->name)).size() * envs.size();
  size_t done = 0;
  std::vector<Measurement> rows;
  PrecomputeStore store(o.precomputeCacheDir);
  const DisplaySpec display = displayOf(c);
  for (const Environment& env : envs)
    for (const Technique* t : ts) {
      // The config's scene (render/job.h: lights included) at the bench's frame size.
      RenderJob job = jobFromConfig(c, *t, env);
      job.width = o.width;
      job.height = o.height;
      const PixelMask mask = surfaceMask(job);
      // Cases that differ only in what the precompute does not read share it (Technique::
      // precomputeKey); its time is the one it took when made, read from the store or not.
      std::map<std::string, PrecomputeCache::Made> made;
      auto precompute = [&]() -> const PrecomputeCache::Made& {
        const std::string key = t->precomputeKey(job.params);
        auto it = made.find(key);
        if (it != made.end()) return it->second;
        const double t0 = wallMs();
        it = made.emplace(key, store.get(job)).first;
        if (o.progressLine) o.progressLine->spend("precomputes", (wallMs() - t0) / 1000.0);
        return it->second;
      };
      precompute();  // the defaults case's, which its reference may need
      // Representation parameters leave the reference alone: one per technique and env, unless a
      // swept parameter changes what is approximated (then one per such case).
      bool baseCached = false;
      const CachedReference baseRef = [&] {
        Part p(o.progressLine, "references");
        return referenceFor(job, [&] { return precompute().pre; }, o.cacheDir, baseCached);
      }();
      bool baseTimed = false;
      for (const SweepCase& sc : sweepCases(*t, c.params.at(t->name))) {
        Measurement m;
        m.technique = t->name;
        m.family = t->family;
        m.env = env.path;
        m.param = sc.param;
        m.value = sc.value;
        m.exact = t->reference == nullptr;
        m.referenceQuality = kReferenceQuality;
        job.params = sc.params;
        const PrecomputeCache::Made& shared = precompute();
        const Precomputed& pre = shared.pre;
        m.precomputeMs = shared.ms;
        m.bytes = pre.bytes() + (t->environment.shadesFromMap() ? env.map.bytes() : 0);
        CachedReference ownRef;
        bool ownCached = false;
        if (sc.changesReference) {
          Part p(o.progressLine, "references");
          ownRef = referenceFor(job, [&] { return pre; }, o.cacheDir, ownCached);
        }
        const CachedReference& ref = sc.changesReference ? ownRef : baseRef;
        m.referenceCached = sc.changesReference ? ownCached : baseCached;
        if (sc.changesReference || !baseTimed) m.referenceMs = m.referenceCached ? 0 : ref.renderMs;
        baseTimed = baseTimed || !sc.changesReference;
        Image shown;
        std::optional<Part> frames(std::in_place, o.progressLine, "GL frames");
        for (size_t b = 0; b < gls.size(); ++b) {
          gls[b]->prepare(job, pre);
          gls[b]->draw();  // warm-up (and the image we measure)
          if (b == 0) shown = gls[b]->read();
          const double ms = medianMs(o.frames, [&] { gls[b]->draw(); });
          (o.backends[b] == "egl" ? m.frameMsEgl : m.frameMsOsmesa) = ms;
        }
        frames.reset();
        const double t0 = wallMs();
        Image cpu = renderCpu(job, pre);
        m.cpuMs = wallMs() - t0;
        if (o.progressLine) o.progressLine->spend("CPU twins", m.cpuMs / 1000.0);
        if (shown.empty()) shown = std::move(cpu);
        else m.twinVerdict = t->toleranceFor(job.params).accepts(diffImages(shown, cpu, DiffOptions{&mask, std::nullopt})).name();
        const DiffStats d = diffImages(shown, ref.reference, DiffOptions{&mask, display});
        m.pixels = d.pixels;
        m.relRmse = d.relRmse;
        m.maxRel = d.maxRel;
        m.p99Rel = d.p99Rel;
        m.maxAbsOverPeak = d.maxAbsOverPeak;
        m.displayRmse = d.displayRmse;
        m.displayMax = d.displayMax;
        m.frameRelRmse = diffImages(shown, ref.reference).relRmse;
        if (!m.exact) {
          const DiffStats r = referenceOwnError(ref, mask, display);
          m.refPixels = r.pixels;
          m.refRelRmse = r.relRmse;
          m.refP99Rel = r.p99Rel;
          m.refDisplayRmse = r.displayRmse;
          m.relNearReference = m.relRmse < kWellAbove * m.refRelRmse;
          m.displayNearReference = m.displayRmse < kWellAbove * m.refDisplayRmse;
        }
        rows.push_back(m);
        if (onCase) onCase(m, CaseImages{shown, ref.reference, mask, sc.changesReference});
        progress(++done, total, t->name);
      }
    }
  return rows;
}

}  // namespace shadelab::report
