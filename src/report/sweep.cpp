#include "report/sweep.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "core/diff.h"
#include "core/error.h"
#include "render/frame.h"
#include "scene/band_limit.h"
#include "scene/environment.h"

namespace shadelab::report {
using Clock = std::chrono::steady_clock;

static double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::vector<SweepCase> sweepCases(const Technique& t, const ParamValues& base) {
  std::vector<SweepCase> cases = {{&t, base, "", ""}};
  for (const ParamSpec& p : t.params)
    for (const ParamValue& v : p.sweep) {
      if (v == base.all().at(p.name)) continue;  // the defaults case covers it
      ParamValues pv = base;
      pv.set(p.name, v);
      cases.push_back({&t, pv, p.name, formatValue(p, v)});
    }
  return cases;
}

double frameMs(const Measurement& m) {
  if (m.frameMsOsmesa >= 0) return m.frameMsOsmesa;
  if (m.frameMsEgl >= 0) return m.frameMsEgl;
  return m.cpuMs;
}

double totalMs(const Measurement& m) { return std::max(m.precomputeMs, 0.0) + frameMs(m); }

std::vector<size_t> paretoFront(const std::vector<Measurement>& rows, bool byMemory) {
  std::vector<size_t> front;
  auto cost = [&](const Measurement& m) { return byMemory ? double(m.bytes) : totalMs(m); };
  for (size_t i = 0; i < rows.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < rows.size() && !dominated; ++j)
      dominated = j != i && cost(rows[j]) <= cost(rows[i]) && rows[j].relRmse <= rows[i].relRmse &&
                  (cost(rows[j]) < cost(rows[i]) || rows[j].relRmse < rows[i].relRmse);
    if (!dominated) front.push_back(i);
  }
  return front;
}

static double medianMs(int runs, const std::function<void()>& f) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    f();
    ms.push_back(msSince(t0));
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

std::vector<Measurement> runSweep(const LabConfig& c, const SweepOptions& o,
                                  const std::function<void(size_t, size_t, const std::string&)>& progress,
                                  const std::function<void(const Measurement&, const CaseImages&)>& onDefaultCase) {
  std::vector<const Technique*> ts;
  if (o.techniques.empty())
    for (const Technique& t : techniques()) ts.push_back(&t);
  else
    for (const std::string& n : o.techniques) ts.push_back(&findTechnique(n));
  // Every environment is read (and refused) before anything is measured.
  std::vector<Environment> envs;
  for (const std::string& e : o.envs) {
    EnvironmentSettings s = c.environment;  // rotation, exposure and band limit of the config
    s.file = e;
    envs.push_back(loadEnvironment(s));
  }
  std::vector<std::unique_ptr<GlRenderer>> gls;
  for (const std::string& b : o.backends) gls.push_back(std::make_unique<GlRenderer>(b));

  size_t total = 0;
  for (const Technique* t : ts) total += sweepCases(*t, c.params.at(t->name)).size() * envs.size();
  size_t done = 0;
  std::vector<Measurement> rows;
  for (const Environment& env : envs)
    for (const Technique* t : ts) {
      RenderJob job;
      job.technique = t;
      job.camera = c.camera;
      job.object = c.sceneObject();
      job.width = o.width;
      job.height = o.height;
      job.env = &env;
      // The reference ignores representation parameters: render it once per technique and env.
      job.params = c.params.at(t->name);
      const Precomputed basePre = precomputeFor(job);
      const Image reference = renderCpu(job, basePre, t->reference != nullptr);
      for (const SweepCase& sc : sweepCases(*t, c.params.at(t->name))) {
        Measurement m;
        m.technique = t->name;
        m.family = t->family;
        m.env = env.path;
        m.param = sc.param;
        m.value = sc.value;
        m.exact = t->reference == nullptr;
        job.params = sc.params;
        auto t0 = Clock::now();
        const Precomputed pre = precomputeFor(job);
        m.precomputeMs = msSince(t0);
        m.bytes = pre.bytes() + (t->readsEnvironmentMap ? env.map.bytes() : 0);
        Image shown;
        for (size_t b = 0; b < gls.size(); ++b) {
          gls[b]->prepare(job, pre);
          gls[b]->draw();  // warm-up (and the image we measure)
          if (b == 0) shown = gls[b]->read();
          const double ms = medianMs(o.frames, [&] { gls[b]->draw(); });
          (o.backends[b] == "egl" ? m.frameMsEgl : m.frameMsOsmesa) = ms;
        }
        t0 = Clock::now();
        Image cpu = renderCpu(job, pre);
        m.cpuMs = msSince(t0);
        if (shown.empty()) shown = std::move(cpu);
        const DiffStats d = diffImages(shown, reference);
        m.relRmse = d.relRmse;
        m.maxRel = d.maxAbs / std::max(d.refRms, 1e-30);
        m.p99Rel = d.p99Rel;
        rows.push_back(m);
        if (sc.param.empty() && onDefaultCase) onDefaultCase(m, CaseImages{shown, reference});
        progress(++done, total, t->name);
      }
    }
  return rows;
}

}  // namespace shadelab::report
