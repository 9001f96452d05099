#include "report/bench_doc.h"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/output_set.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {

// The vocabulary. Times are medians of the runs a benchmark's settings say; "_ms" wall clock
// unless the key says otherwise.
constexpr BenchField kFields[] = {
    // What a row is about.
    {"table", "which table of the benchmark the row belongs to"},
    {"technique", "registry name of the technique (shadelab list)"},
    {"family", "the technique's family (its src/ and glsl/ folder)"},
    {"env", "environment, by its file's stem"},
    {"object", "the analytic object: sphere | plane | torus"},
    {"backend", "GL backend: osmesa | egl | egl-gl"},
    {"device", "the GL renderer's own description"},
    {"param", "the parameter swept in this row (\"\": the defaults)"},
    {"value", "its value"},
    {"case", "the setting measured, in words"},
    {"command", "the command timed"},
    {"binary", "after: this build; before: the --before binary, in the same run"},
    {"lobe", "glossy lobe: phong | gauss | ggx"},
    {"chain", "glossy chain: seed (one lobe a mip level) | accurate (glossy/lobe_chain.h)"},
    {"lobes", "lobes the glossy chain holds"},
    {"top_exponent", "the exponent of the glossy chain's sharpest lobe"},
    {"layout", "the glossy chain's layout: cube | equirect | paraboloid"},
    {"level", "mip level of the glossy chain (0: the sharpest)"},
    {"exponent", "the lobe exponent of the level, or of the lookup"},
    {"order", "SH order (bands 0..order-1)"},
    {"roughness", "perceptual roughness r (GGX alpha = r^2)"},
    {"nv", "n.v, the cosine of the view direction from the normal"},
    {"method", "how the figure's quantity was computed"},
    {"cache", "warm: the data just read (in cache as far as it fits); cold: the caches evicted first"},
    {"against", "what the row's error figures are measured against"},
    {"width", "frame or map width, pixels or texels"},
    {"height", "frame or map height, pixels or texels"},
    {"quantity", "what the technique computes: radiance | irradiance"},
    // `shadelab bench` (the sweep): see its error_definition.
    {"precompute_ms", "the technique's precompute step (measured once per precompute key: cases that differ only in what it does not read share it)"},
    {"frame_ms_osmesa", "one frame on osmesa (-1: not timed)"},
    {"frame_ms_egl", "one frame on egl (-1: not timed)"},
    {"cpu_ms", "one frame of the CPU twin"},
    {"bytes", "size of the precomputed representation"},
    {"floats", "size of the representation in floats (bytes / 4): what a shader reads per probe"},
    {"pareto", "the row is on the Pareto front of floats against rel_rmse for its environment"},
    {"pixels", "pixels (or samples) the error figures are over"},
    {"rel_rmse", "relative RMSE: sqrt(sum |a-b|^2 / sum |b|^2) (core/diff.h)"},
    {"max_rel", "largest per-pixel relative error |a-b| / max(|b|, 1e-4 RMS |b|)"},
    {"p99_rel", "99th percentile of that per-pixel relative error"},
    {"max_abs", "largest |a-b|"},
    {"max_abs_over_peak", "largest |a-b| / largest |b|"},
    {"display_rmse", "RMS difference in 8-bit sRGB code values after exposure and tone map"},
    {"display_max", "largest difference in 8-bit sRGB code values after exposure and tone map"},
    {"frame_rel_rmse", "rel_rmse over every pixel, background included"},
    {"twin_verdict", "the GL frame against the CPU twin by the technique's tolerance (core/diff.h's one rule): PASS, WARN or FAIL; empty without GL"},
    {"reference_quality", "sample multiplier of the reference"},
    {"ref_pixels", "pixels the reference's own error is measured over"},
    {"ref_rel_rmse", "the reference's own rel_rmse (against itself at check quality)"},
    {"ref_p99_rel", "the reference's own p99_rel"},
    {"ref_display_rmse", "the reference's own display_rmse"},
    {"rel_near_reference", "rel_rmse is under well_above times the reference's own"},
    {"display_near_reference", "display_rmse is under well_above times the reference's own"},
    {"reference_ms", "rendering the reference (0: read from the cache)"},
    {"reference_cached", "the reference was read from the cache"},
    {"exact", "the technique is its own reference"},
    // The other benchmarks.
    {"ms", "median wall time of what the row names"},
    {"process_cpu_ms", "median CPU time (user + system, all threads) of what the row names"},
    {"gl_ms", "one GL frame, glFinish included"},
    {"trivial_ms", "one frame of a trivial full-screen shader on the same backend and size"},
    {"over_trivial", "gl_ms / trivial_ms"},
    {"cpu_over_gl", "cpu_ms / gl_ms"},
    {"cpu_mpix_per_s", "CPU twin throughput, megapixels a second"},
    {"gl_vs_cpu_rel_rmse", "rel_rmse of the GL frame against the CPU twin's"},
    {"min_e", "lowest irradiance component over the normals (below 0: ringing)"},
    {"sigma_deg", "angular radius of the sphere light"},
    {"theta_deg", "angle of the sphere light's centre from the normal"},
    {"seed_over_exact_minus_1", "the seed formula's irradiance over the exact one, minus 1"},
    {"exact_over_radiance", "the exact irradiance over the light's radiance"},
    {"over_stream", "ms / streaming the same texels once (same map, same cache state)"},
    {"brute_force_ms", "the brute-force computation of the same result"},
    {"extrapolated", "brute_force_ms is extrapolated from its time per texel on sampled texels"},
    {"speedup", "brute_force_ms / ms"},
    {"levels_rms_rel_rmse", "RMS over the chain's levels of their rel_rmse"},
    {"blocks_per_sigma", "the glossy fast path's setting: box blocks per lobe sigma (glossy/prefilter.h)"},
    {"meets_max_error", "rel_rmse is within the run's --max-error"},
    {"chosen", "the setting the fast path takes for --max-error: the cheapest that meets it, else the most accurate"},
    {"default_setting", "the level's default setting (glossy::defaultBlocksPerSigma)"},
    {"peak_rss_mb", "peak resident memory of the process (wait4 ru_maxrss), MiB"},
    {"held_mb", "what the command must hold: decoded source + chain (+ the reference's texel list), MiB"},
    {"over_held", "peak_rss_mb / held_mb (bench glossy: (the source + peak_extra_mb) / held_mb)"},
    {"peak_extra_mb", "resident memory a step adds at its peak (VmHWM reset before it, less VmRSS before), MiB"},
    {"frame_mb", "one frame of float RGB at the row's size, MiB"},
    {"budget_mb", "the stated peak-memory budget for any input within the limits (docs/limits.md), MiB"},
    {"within_budget", "the command succeeded with peak_rss_mb <= budget_mb"},
    {"over_noop", "ms / a C program that does nothing"},
    {"over_decode", "ms / decoding the environment in a fresh child process (wall)"},
    {"over_decode_cpu", "process_cpu_ms / the decode's CPU time"},
    {"light", "the light's kind (shadelab list --lights)"},
    {"elevation", "where the light sits against the surface's horizon: above | grazing | straddling"},
    {"view_deg", "the camera's elevation over the plane, degrees (\"default\": the sphere's camera)"},
    {"point_gl_ms", "one GL frame of a point light at the light's centre, shaded by ggx, in the same run"},
    {"over_point", "gl_ms / point_gl_ms"},
    {"reference_us_per_pixel", "the reference's wall time per object pixel at quality 1, on every thread, precompute excluded"},
    {"twin_us_per_pixel", "the CPU twin's wall time per object pixel, the same way"},
    {"over_twin", "reference_us_per_pixel / twin_us_per_pixel"},
    {"max_rel_rmse", "the largest rel_rmse over the cells the row summarises"},
    {"max_display_rmse", "the largest display_rmse over the cells the row summarises"},
};

bool finiteNumbers(const Json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured())
    for (const auto& v : j) if (!finiteNumbers(v)) return false;
  return true;
}

}  // namespace

std::span<const BenchField> benchFields() { return kFields; }

const BenchField* findBenchField(std::string_view key) {
  for (const BenchField& f : kFields)
    if (f.key == key) return &f;
  return nullptr;
}

BenchDoc::BenchDoc(std::string benchmark, std::string question)
    : benchmark_(std::move(benchmark)), question_(std::move(question)) {}

void BenchDoc::add(const std::string& table, const Json& row) {
  Json r = {{"table", table}};
  for (const auto& [k, v] : row.items()) r[k] = v;
  rows_.push_back(std::move(r));
}

Json BenchDoc::toJson() const {
  Json fields = Json::object();
  for (const Json& r : rows_)
    for (const auto& [k, v] : r.items()) {
      const BenchField* f = findBenchField(k);
      SHADELAB_ASSERT(f, benchmark_ + " benchmark: row key \"" + k + "\" is not in the vocabulary (report/bench_doc.cpp)");
      if (!finiteNumbers(v))
        throw Error(benchmark_ + " benchmark: a non-finite " + k + " was measured (" + r.value("technique", r.value("case", "")) +
                    "); nothing written (please report this)");
      fields[k] = std::string(f->meaning);
    }
  double load = -1;
  getloadavg(&load, 1);
  Json doc = {{"schema", kSchema}, {"benchmark", benchmark_}, {"question", question_}, {"settings", settings_},
              {"machine", {{"online_cpus", sysconf(_SC_NPROCESSORS_ONLN)}, {"omp_threads", omp_get_max_threads()},
                           {"load_average_1m", load}}},
              {"fields", fields}, {"rows", rows_}};
  for (const auto& [k, v] : extra_.items()) doc[k] = v;
  return doc;
}

void BenchDoc::show(std::string table, std::string title, std::vector<std::string> columns) {
  for (const std::string& k : columns)
    SHADELAB_ASSERT(findBenchField(k), benchmark_ + " benchmark: column \"" + k + "\" is not in the vocabulary (report/bench_doc.cpp)");
  layouts_.push_back({std::move(table), std::move(title), std::move(columns)});
}

void BenchDoc::notef(const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string line(size_t(std::max(n, 0)), '\0');
  std::vsnprintf(line.data(), line.size() + 1, format, again);
  va_end(again);
  note(std::move(line));
}

void BenchDoc::write(const std::string& path) const {
  if (path.empty()) throw Error("--json was given an empty value");
  writeWholeFile(path, toJson().dump(2) + "\n");
}

void writeWholeFile(const std::string& path, const std::string& text) {
  const fs::path p(path);
  OutputSet set(p.has_parent_path() ? p.parent_path().string() : ".");
  std::ofstream out(set.stage(p.filename().string()));
  out << text;
  out.close();
  if (!out) throw Error(path + ": cannot write");
  set.commit();
}

Json diffFields(const DiffStats& d) {
  Json j = {{"pixels", d.pixels}, {"rel_rmse", d.relRmse}, {"max_rel", d.maxRel}, {"p99_rel", d.p99Rel},
            {"max_abs", d.maxAbs}, {"max_abs_over_peak", d.maxAbsOverPeak}};
  if (d.displayRmse >= 0) j["display_rmse"] = d.displayRmse, j["display_max"] = d.displayMax;
  return j;
}

}  // namespace shadelab::report
