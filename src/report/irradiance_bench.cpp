#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "core/progress.h"
#include "core/timing.h"
#include "core/error.h"
#include "core/limits.h"
#include "irradiance/ground_truth.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"
#include "report/sweep.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "technique/registry.h"

namespace shadelab::report {

namespace {

bool selected(const IrradianceBenchOptions& o, const Technique& t) {
  return o.techniques.empty() || std::find(o.techniques.begin(), o.techniques.end(), t.name) != o.techniques.end();
}

std::vector<glm::vec3> evalAll(const SweepCase& c, const Environment& env, const std::vector<glm::vec3>& normals, size_t* bytes) {
  const Precomputed pre = c.technique->prepare(env, c.params);
  *bytes = pre.bytes();
  const CpuShader shade = c.technique->cpu(ShadeInputs{c.params, pre, env});
  std::vector<glm::vec3> out;
  for (glm::vec3 n : normals) {
    Surface s{};
    s.normal = n, s.view = n;
    out.push_back(shade(s));
  }
  return out;
}

struct Grid {
  const Technique* technique;
  std::string a, b;
};

// "technique:a,b", both parameters of the technique (throws Error naming the flag otherwise).
Grid parseGrid(const std::string& g) {
  const size_t colon = g.find(':'), comma = g.find(',', colon == std::string::npos ? 0 : colon);
  if (colon == std::string::npos || comma == std::string::npos)
    throw Error("--grid " + g + ": expected TECHNIQUE:PARAM,PARAM (e.g. sh-irradiance:order,window)");
  Grid out{&findTechnique(g.substr(0, colon)), g.substr(colon + 1, comma - colon - 1), g.substr(comma + 1)};
  if (out.technique->quantity != Quantity::Irradiance)
    throw Error("--grid " + limits::echo(g) + ": " + out.technique->name + " is not an irradiance technique (bench irradiance measures those)");
  for (const std::string& p : {out.a, out.b})
    if (!out.technique->param(p)) throw Error("--grid " + limits::echo(g) + ": " + out.technique->name + " has no parameter '" + limits::echo(p) + "'");
  if (out.a == out.b) throw Error("--grid " + limits::echo(g) + ": parameter '" + limits::echo(out.a) + "' is given twice (a grid crosses two)");
  return out;
}

// The registry's sweep of t, or the grid named for it.
std::vector<SweepCase> casesOf(const Technique& t, const std::vector<Grid>& grids) {
  const ParamValues base(t.params);
  for (const Grid& g : grids)
    if (g.technique == &t) return sweepGrid(t, base, g.a, g.b);
  return sweepCases(t, base);
}

// Every level-0 texel the precompute made (its maps and cube faces), for a texel-by-texel diff.
std::vector<glm::vec3> texels(const Precomputed& p) {
  std::vector<glm::vec3> out;
  for (const auto& [k, tex] : p.textures) out.insert(out.end(), tex.levels[0].pixels.begin(), tex.levels[0].pixels.end());
  for (const auto& [k, cube] : p.cubes)
    for (const Texture2D& f : cube.faces) out.insert(out.end(), f.levels[0].pixels.begin(), f.levels[0].pixels.end());
  return out;
}

std::string key(const ParamValues& p) {
  std::string k;
  for (const auto& [name, v] : p.all()) k += name + "=" + formatValue(v) + ";";
  return k;
}

// The shipped environments by name (media/world/<name>.exr), each read once.
class Environments {
 public:
  const Environment& operator()(const std::string& name) {
    auto it = loaded_.find(name);
    if (it == loaded_.end()) it = loaded_.emplace(name, loadEnvironment(mediaFile("world/" + name + ".exr"), 0, 0)).first;
    return it->second;
  }

 private:
  std::map<std::string, Environment> loaded_;
};

void errorTable(const IrradianceBenchOptions& o, const std::vector<Grid>& grids, Environments& envs, BenchDoc& doc,
                const std::vector<glm::vec3>& normals, ProgressLine& progress) {
  for (const std::string& name : o.envs) {
    const Environment& env = envs(name);
    const std::vector<glm::dvec3> truth = [&] {
      auto t = progress.time("brute force");
      return irradiance::GroundTruth(env).irradiance(normals);
    }();
    std::vector<Json> rows;
    for (const Technique& t : techniques()) {
      if (t.quantity != Quantity::Irradiance || !t.environment.needed(ParamValues(t.params)) || !selected(o, t)) continue;
      for (const SweepCase& c : casesOf(t, grids)) {
        size_t bytes = 0;
        const std::vector<glm::vec3> got = evalAll(c, env, normals, &bytes);
        const DiffStats d = diffValues(got, truth);
        double lo = 1e300;
        for (const glm::vec3& g : got) lo = std::min({lo, double(g.x), double(g.y), double(g.z)});
        Json row = {{"env", name}, {"technique", t.name}, {"param", c.param}, {"value", c.value},
                    {"against", "brute force over every texel (irradiance/ground_truth.h)"}, {"bytes", bytes},
                    {"floats", bytes / sizeof(float)}};
        row.update(diffFields(d));
        row["min_e"] = lo;
        rows.push_back(row);
      }
      progress.step(name + " " + t.name);
    }
    // The fewest numbers: no other setting is both smaller and more accurate.
    for (size_t i = 0; i < rows.size(); ++i) {
      bool dominated = false;
      for (size_t j = 0; j < rows.size() && !dominated; ++j) {
        const size_t bi = rows[i]["bytes"], bj = rows[j]["bytes"];
        const double ei = rows[i]["rel_rmse"], ej = rows[j]["rel_rmse"];
        dominated = j != i && bj <= bi && ej <= ei && (bj < bi || ej < ei);
      }
      rows[i]["pareto"] = !dominated;
    }
    for (const Json& r : rows) doc.add("errors", r);
  }
}

void projectionTable(const IrradianceBenchOptions& o, Environments& envs, BenchDoc& doc) {
  const Environment& city = envs("city");
  const Image& img = city.map.levels[0];
  volatile double sink = 0;
  const double stream = medianMs(o.runs, [&] { sink = sink + sh::streamSum(img); });
  const double sh9 = medianMs(o.runs, [&] { sink = sink + sh::project(img, 3)[0].x; });
  const double streamCold = medianMs(o.runs, [&] { sink = sink + sh::streamSum(img); }, {.cold = true});
  const double sh9Cold = medianMs(o.runs, [&] { sink = sink + sh::project(img, 3)[0].x; }, {.cold = true});
  const double sh16 = medianMs(std::max(3, o.runs / 3), [&] { sink = sink + sh::project(img, 16)[0].x; });
  const double ref = medianMs(1, [&] { sink = sink + sh::projectReference(img, 3)[0].x; });
  doc.notef("SH projection timed on the %dx%d city map, %d OpenMP threads", img.width, img.height, omp_get_max_threads());
  auto row = [&](const char* method, int order, const char* cache, double ms, double over) {
    Json r = {{"env", "city"}, {"width", img.width}, {"height", img.height}, {"method", method}, {"cache", cache}, {"ms", ms}};
    if (order > 0) r["order"] = order;
    if (over > 0) r["over_stream"] = over;
    doc.add("projection", r);
  };
  row("stream texels once (sh::streamSum)", 0, "warm", stream, 1);
  row("sh::project", 3, "warm", sh9, sh9 / stream);
  row("stream texels once (sh::streamSum)", 0, "cold", streamCold, 1);
  row("sh::project", 3, "cold", sh9Cold, sh9Cold / streamCold);
  row("sh::project", 16, "warm", sh16, sh16 / stream);
  row("sh::projectReference (per texel)", 3, "warm", ref, ref / stream);
}

// Each technique with a generation `method` (0: brute force over every texel, the registry's
// convention) at each case of its sweep, against its own brute force at the same settings.
void generationTable(const IrradianceBenchOptions& o, Environments& envs, BenchDoc& doc, ProgressLine& progress) {
  for (const std::string& name : o.envs) {
    const Environment& env = envs(name);
    for (const Technique& t : techniques()) {
      if (t.quantity != Quantity::Irradiance || !t.param("method") || !selected(o, t)) continue;
      const ParamValues base(t.params);
      std::map<std::string, std::pair<std::vector<glm::vec3>, double>> brute;  // by settings
      for (const SweepCase& c : sweepCases(t, base)) {
        if (c.params.integer("method") == 0) continue;
        // Its brute force: the case's settings but those only a method reads (ParamSpec::sweepWith).
        ParamValues slow = base;
        for (const ParamSpec& p : t.params)
          if (p.sweepWith.empty() && p.name != "method" && !(c.params.all().at(p.name) == base.all().at(p.name)))
            slow.set(p.name, c.params.all().at(p.name));
        slow.set("method", 0);
        auto& [truth, slowMs] = brute[key(slow)];
        if (truth.empty()) {
          Precomputed ps;
          slowMs = medianMs(1, [&] { ps = t.prepare(env, slow); });
          truth = texels(ps);
        }
        Precomputed pf;
        const double fastMs = medianMs(std::max(3, o.runs / 3), [&] { pf = t.prepare(env, c.params); });
        const std::vector<glm::vec3> got = texels(pf);
        SHADELAB_ASSERT(got.size() == truth.size(), t.name + ": the brute-force map has another size");
        std::vector<glm::dvec3> truthD(truth.begin(), truth.end());
        const DiffStats d = diffValues(got, truthD);  // every texel of the map
        Json row = {{"env", name}, {"technique", t.name}, {"param", c.param}, {"value", c.value}, {"against", "the same map made by brute force (method 0)"},
                    {"ms", fastMs}, {"brute_force_ms", slowMs}, {"speedup", slowMs / fastMs}};
        row.update(diffFields(d));
        doc.add("generation", row);
      }
      progress.step(name + " " + t.name + " generation");
    }
  }
}

}  // namespace

BenchDoc runIrradianceBench(const IrradianceBenchOptions& o) {
  if (o.normals < 1 || o.runs < 1) throw Error("--normals and --runs must be >= 1");
  for (const std::string& t : o.techniques)
    if (findTechnique(t).quantity != Quantity::Irradiance)  // a known name, of this benchmark's kind
      throw Error("--techniques " + limits::echo(t) + ": " + t + " is not an irradiance technique (bench irradiance measures those)");
  std::vector<Grid> grids;
  for (const std::string& g : o.grids) {
    grids.push_back(parseGrid(g));
    for (size_t i = 0; i + 1 < grids.size(); ++i)
      if (grids[i].technique == grids.back().technique)
        throw Error("--grid " + limits::echo(g) + ": a second grid for " + grids.back().technique->name + " (one grid per technique)");
  }
  BenchDoc doc("irradiance", "how far each irradiance technique and setting is from brute force, and what SH projection "
                             "and map generation cost");
  doc.settings() = {{"normals", o.normals}, {"runs", o.runs}, {"threads", o.threads},
                    {"envs", o.envs}, {"techniques", o.techniques}, {"grids", o.grids}, {"generation", o.generation}};
  doc.notef("errors over %d normals against brute force (its own error: float summation, ~1e-6)", o.normals);
  doc.show("errors", "each technique and setting against brute force (pareto: no other is both smaller and more accurate)",
           {"env", "technique", "param", "value", "floats", "rel_rmse", "p99_rel", "max_rel", "max_abs_over_peak", "min_e", "pareto"});
  doc.show("projection", "SH projection against streaming the same texels once (the goal for SH9 cold: over_stream <= 2)",
           {"env", "method", "cache", "order", "ms", "over_stream"});
  doc.show("generation", "each generation method against its brute force, method 0 (the goal: speedup >= 100 at rel_rmse <= 0.005)",
           {"env", "technique", "param", "value", "ms", "brute_force_ms", "speedup", "rel_rmse", "max_rel"});
  const std::vector<glm::vec3> normals = irradiance::sphereDirections(o.normals);
  Environments envs;
  size_t errorCases = 0, generationCases = 0;
  for (const Technique& t : techniques()) {
    if (t.quantity != Quantity::Irradiance || !selected(o, t)) continue;
    errorCases += t.environment.needed(ParamValues(t.params));
    generationCases += t.param("method") != nullptr;
  }
  ProgressLine progress("bench irradiance", o.envs.size() * (errorCases + (o.generation ? generationCases : 0)) + 1);
  errorTable(o, grids, envs, doc, normals, progress);
  omp_set_num_threads(o.threads);  // the timings: one thread is the steadiest on a shared machine
  {
    auto t = progress.time("SH projection timing");
    projectionTable(o, envs, doc);
  }
  progress.step("SH projection timing");
  if (o.generation) generationTable(o, envs, doc, progress);
  progress.finish();
  return doc;
}

}  // namespace shadelab::report
