// The benchmarks beside the speed/accuracy sweep, run as `shadelab bench <name>` (cli/bench_command.cpp):
// each returns its rows (a BenchDoc, report/bench_doc.h), which one printer writes as text
// tables, JSON and CSV; each declares its flags beside its options (flags(), report/bench_flag.h),
// which cli/bench_command.cpp binds to the command line with --json and --csv.
// A technique's parameter values come from the registry (ParamSpec::sweep, report/sweep.h); what
// no parameter holds (SH orders, roughness x n.v, a light's angle or elevation) is an option
// below with its default, set by a flag. Ratios are taken within one run (the machine is shared
// and noisy); times are medians (core/timing.h).
#pragma once
#include <string>
#include <vector>

#include "core/backends.h"
#include "core/limits.h"
#include "report/bench_doc.h"
#include "report/bench_flag.h"
#include "core/paths.h"
#include "scene/lights.h"

namespace shadelab::report {

inline std::string mediaFile(const std::string& relative) { return shadelab::dataDir() + "/media/" + relative; }

// Every technique's GL frame against a trivial full-screen shader and a background-only frame,
// and its CPU twin on the same frame.
struct FrameBenchOptions {
  static constexpr const char* kName = "frame";
  static constexpr const char* kAbout = "each technique's GL frame against a trivial shader and the background, and its CPU twin";
  int width = 1280, height = 720, frames = 15, cpuFrames = 5, warmup = 3;
  std::vector<std::string> backends{"osmesa", "egl"};
  std::string env = mediaFile("world/city.exr");
  BenchFlags flags() {
    return {BenchFlag{"--width", &width}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--height", &height}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--frames", &frames, "GL frames timed per technique (median)"}.within(1, 1000),
            BenchFlag{"--cpu-frames", &cpuFrames, "CPU-twin frames timed per technique"}.within(1, 1000),
            BenchFlag{"--warmup", &warmup, "GL frames drawn before timing"}.within(0, 1000),
            BenchFlag{"--backends", &backends, "GL backends"},
            BenchFlag{"--env,-e", &env, "environment"}};
  }
};
BenchDoc runFrameBench(const FrameBenchOptions& o);

// The lighting techniques with an exact reference, under the default light rig: error against
// it over the object's pixels at each registry sweep value, GL and CPU frame time; the seed's
// sphere-light formula against the exact one as the light sinks below the horizon.
struct LightsBenchOptions {
  static constexpr const char* kName = "lights";
  static constexpr const char* kAbout = "the rig-lit techniques against their exact reference at each sweep value; frame times";
  int width = 320, height = 180, frames = 9, cpuFrames = 3;
  std::string backend = "osmesa";
  std::vector<std::string> objects{"sphere", "plane"};
  BenchFlags flags() {
    return {BenchFlag{"--width", &width}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--height", &height}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--frames", &frames, "GL frames timed per technique (median)"}.within(1, 1000),
            BenchFlag{"--cpu-frames", &cpuFrames, "CPU-twin frames timed per technique"}.within(1, 1000),
            BenchFlag{"--backend", &backend, backendNames(Backends::Gl, " | ")},
            BenchFlag{"--objects", &objects, "sphere, plane, torus"}};
  }
};
BenchDoc runLightsBench(const LightsBenchOptions& o);

// The irradiance techniques against brute force over a sphere of normals, at their defaults and
// at each registry sweep value (grid: two parameters crossed, e.g. SH order x window); SH9
// projection against streaming the same texels once; each generation method of a technique with a
// `method` parameter against its brute force (method 0) at the same settings.
struct IrradianceBenchOptions {
  int normals = 2000, runs = 15, threads = 1;
  std::vector<std::string> envs{"city", "sunrise", "studio"};  // media/world/<name>.exr
  std::vector<std::string> techniques;                         // empty: every irradiance technique
  std::vector<std::string> grids{"sh-irradiance:order,window"};
  bool generation = true;
  static constexpr const char* kName = "irradiance";
  static constexpr const char* kAbout = "irradiance techniques against brute force at each sweep value; SH projection and map generation times";
  BenchFlags flags() {
    return {BenchFlag{"--normals", &normals, "normals (Fibonacci sphere) for the error figures"}.within(1, 1000000),
            BenchFlag{"--runs", &runs, "timed runs per fast measurement (median)"}.within(1, 1000),
            BenchFlag{"--threads", &threads, "OpenMP threads for the timings (1: steadiest on a shared machine)"}.within(1, 1024),
            BenchFlag{"--envs", &envs, "media/world/<name>.exr"},
            BenchFlag{"--techniques,-t", &techniques, "irradiance techniques (default: all)"}.noDefault(),
            BenchFlag{"--grid", &grids, "TECHNIQUE:A,B: cross the registry sweeps of A and B"}.repeated(),
            BenchFlag{"!--no-generation", &generation, "skip the brute-force generation table (minutes)"}};
  }
};
BenchDoc runIrradianceBench(const IrradianceBenchOptions& o);

// SH projection time against order: direct float and double sums and the FFT azimuthal sums,
// on the map and on it upsampled to 4096 wide, against streaming the same texels once.
struct ShBenchOptions {
  int runs = 5, threads = 0;
  std::vector<int> orders{1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
  bool cpuTime = false;
  std::string env = mediaFile("world/city.exr");
  static constexpr const char* kName = "sh";
  static constexpr const char* kAbout = "SH projection time against order: direct float/double and FFT sums, against streaming the texels; SH rotation against reprojection";
  BenchFlags flags() {
    return {BenchFlag{"--runs", &runs, "runs per figure (median)"}.within(1, 1000),
            BenchFlag{"--orders", &orders, "SH orders to time"},
            BenchFlag{"--threads", &threads, "OpenMP threads (default: all)"}.within(0, 1024).noDefault(),
            BenchFlag{"--cpu-time", &cpuTime, "time by process CPU time instead of wall time"},
            BenchFlag{"--env,-e", &env, "the map (and it upsampled to 4096 wide)"}};
  }
};
BenchDoc runShBench(const ShBenchOptions& o);

// The glossy prefilter's fast path (a size^2 cube, levels levels, Phong and Gauss lobes): its time
// and its error against brute force over the full-resolution source, per level; the face-edge
// texels with and without the cross-face filter; each level's settings, time against error; the
// GGX chain of the same size by FIS against the exact convolution, in the same run.
struct GlossyBenchOptions {
  int size = 256, levels = 8, samples = 200, runs = 3, ggxSamples = 64;
  double maxError = 0.005;  // the budget the level table marks its choice for (the level table's default)
  std::string env = mediaFile("world/city.exr");
  static constexpr const char* kName = "glossy";
  static constexpr const char* kAbout = "the glossy prefilter's fast path: time, and error against brute force per level";
  BenchFlags flags() {
    return {BenchFlag{"--size", &size, "face side of level 0"}.within(4, 2048),
            BenchFlag{"--levels", &levels, "levels of the chain"}.chainLevels(12),
            BenchFlag{"--samples", &samples, "texels per level checked against brute force; the chain lookups take 32 directions a sample (at most 6 size^2 and 4096)"}.within(4, 100000),
            BenchFlag{"--runs", &runs, "timed runs (median)"}.within(1, 1000),
            BenchFlag{"--ggx-samples", &ggxSamples, "FIS samples per texel of the GGX chain"}.within(1, 65536),
            BenchFlag{"--max-error", &maxError, "the budget the level table marks its choice for"}.aboveZero("0.01"),
            BenchFlag{"--env,-e", &env, "environment"}};
  }
};
BenchDoc runGlossyBench(const GlossyBenchOptions& o);

// The GGX split sum against the full integral over directions (normals on a Fibonacci sphere,
// the view at each n.v), stage by stage: the split itself (exact prefilter, exact DFG), then
// FIS, the chain's mip mapping, the DFG table's size and depth, and the seed's Phong chain at
// the matched exponent (glossy::phongExponentForAlpha).
struct SplitSumBenchOptions {
  std::vector<std::string> envs{"city", "sunrise", "studio"};  // media/world/<name>.exr
  std::vector<double> roughness{0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0};
  std::vector<double> nv{1.0, 0.7, 0.4, 0.2, 0.05};
  std::vector<float> f0{0.95f, 0.93f, 0.88f};
  int directions = 24, size = 128, levels = 6, samples = 64;
  static constexpr const char* kName = "split-sum";
  static constexpr const char* kAbout = "the GGX split sum's error against the full integral, stage by stage, over roughness x n.v";
  BenchFlags flags() {
    return {BenchFlag{"--envs", &envs, "media/world/<name>.exr"},
            BenchFlag{"--roughness", &roughness, "perceptual roughness values"},
            BenchFlag{"--nv", &nv, "n.v values"},
            BenchFlag{"--directions", &directions, "directions per cell"}.within(2, 100000),
            BenchFlag{"--size", &size, "face side of the chains' level 0"}.within(4, 2048),
            BenchFlag{"--levels", &levels, "levels of the chains"}.within(2, 12),
            BenchFlag{"--samples", &samples, "FIS samples per texel"}.within(1, 65536)};
  }
};
BenchDoc runSplitSumBench(const SplitSumBenchOptions& o);

// The kinds `bench area-lights` lights by: those with a shape (an intersect) that the benchmarks
// place (a build), in light_kinds.h's order; and their names joined by sep.
std::vector<LightKind> areaLightsBenchKinds();
std::string areaLightsBenchKindNames(const std::string& sep);

// GGX specular from one rect or sphere light by each shipped approximation (LTC: exact clip or
// clipless, 64^2 or 32^2, float or half; Karis at c = 1/3 and 1/2, renormalised or not; the point
// at the centre) against the exact integral over the light, over roughness x view x elevation on
// the plane and the sphere; each one's GL frame against a point light's in the same run.
struct AreaLightsBenchOptions {
  std::vector<double> roughness{0.05, 0.15, 0.4, 1.0};
  std::vector<double> views{45, 10};  // the camera's elevation over the plane, degrees
  std::vector<std::string> elevations{"above", "grazing", "straddling"};
  std::vector<std::string> objects{"plane", "sphere"};
  // Named by the kinds' registry (scene/light_kinds.h), so a renamed kind renames the default too.
  std::vector<std::string> lights{lightKindName(LightKind::Rect), lightKindName(LightKind::Sphere)};
  int width = 64, height = 36, frames = 9, timeWidth = 640, timeHeight = 360;  // small error frames: the cells multiply
  std::string backend = "osmesa", cache;  // backend "none": no frame times
  static constexpr const char* kName = "area-lights";
  static constexpr const char* kAbout = "specular from area lights: each approximation against the exact integral, and its frame against a point light's";
  BenchFlags flags() {
    return {BenchFlag{"--roughness", &roughness, "perceptual roughness values"},
            BenchFlag{"--views", &views, "the camera's elevation over the plane, degrees"},
            BenchFlag{"--elevations", &elevations, "above | grazing | straddling"},
            BenchFlag{"--objects", &objects, "plane | sphere"},
            BenchFlag{"--lights", &lights, areaLightsBenchKindNames(" | ") + " (each a cell of every other axis)"},
            BenchFlag{"--width", &width, "frame width of the error figures"}.within(8, 1024),
            BenchFlag{"--height", &height, "frame height of the error figures"}.within(8, 1024),
            BenchFlag{"--frames", &frames, "timed GL frames (median)"}.within(1, 1000),
            BenchFlag{"--time-width", &timeWidth, "frame width of the timing"}.within(8, 4096),
            BenchFlag{"--time-height", &timeHeight, "frame height of the timing"}.within(8, 4096),
            BenchFlag{"--backend", &backend, "GL backend of the timing (none: no frame times)"},
            BenchFlag{"--cache", &cache, "folder for references kept between runs"}.noDefault()};
  }
};
// Its rows are also what `advise --kind area-lights` chooses from (cli/advise_command.cpp).
BenchDoc runAreaLightsBench(const AreaLightsBenchOptions& o);

// Each command's start-up (fresh processes: wall, CPU, peak memory) against a C program that
// does nothing and against decoding the environment in a fresh child; optionally another binary in the
// same run; then the glossy chain makers' peak memory against what they must hold.
struct StartupBenchOptions {
  int runs = 15;
  bool memory = true;
  double timeLimitS = limits::kStartupTimeLimitS;  // per child: the slowest command takes ~10 s on a loaded machine
  std::string before, env = mediaFile("world/city.exr");
  static constexpr const char* kName = "startup";
  static constexpr const char* kAbout = "each command's start-up and peak memory against a program that does nothing";
  BenchFlags flags() {
    return {BenchFlag{"--runs", &runs, "fresh processes per command (median)"}.within(1, 1000),
            BenchFlag{"--before", &before, "another shadelab binary to time in the same run (e.g. main's)"}.noDefault(),
            BenchFlag{"--time-limit", &timeLimitS, "seconds a command may run before it is killed and named"}.within(1.0, 3600.0),
            BenchFlag{"--env,-e", &env, "environment for eval/render and the decode figure"},
            BenchFlag{"!--no-memory", &memory, "skip the glossy commands' peak-memory table"}};
  }
};
BenchDoc runStartupBench(const StartupBenchOptions& o);

// Peak memory of the largest renders within the limits (docs/limits.md: a 4096 x 4096 frame of
// an 8192 x 4096 environment) on each backend, of `compare` at that size, of `render -t all`
// against one technique at a smaller size, of `bench` at its largest frame and of `prefilter`
// at its largest chain, each a fresh process, against the stated budget
// (limits::kMemoryBudgetMiB); optionally another binary in the same run. Fails when a command of
// this build is over the budget.
struct MemoryBenchOptions {
  std::string size = "4096x4096", allSize = "1024x512";
  std::vector<std::string> backends{"cpu", "osmesa"};
  double budgetMb = double(limits::kMemoryBudgetMiB), timeLimitS = limits::kMemoryTimeLimitS;
  bool full = true;  // also compare, bench and prefilter at their limits
  std::string before, env;  // env empty: an 8192 x 4096 map made for the run
  static constexpr const char* kName = "memory";
  static constexpr const char* kAbout = "peak memory of the largest renders within the limits against the budget";
  BenchFlags flags() {
    return {BenchFlag{"--size", &size, "the largest render, WxH (the limit: 16 Mi pixels)"},
            BenchFlag{"--all-size", &allSize, "size of `render -t all` against one technique"},
            BenchFlag{"--backends", &backends, "backends of the largest render"},
            BenchFlag{"--before", &before, "another shadelab binary to measure in the same run (e.g. main's)"}.noDefault(),
            BenchFlag{"--time-limit", &timeLimitS, "seconds a command may run before it is killed and named"}.within(1.0, 86400.0),
            BenchFlag{"--env,-e", &env, "environment (default: an 8192x4096 map made for the run, the largest input)"}.noDefault(),
            BenchFlag{"!--quick", &full, "only the renders (not compare, bench and prefilter at their limits)"}};
  }
};
// Its doc's failure() names the commands of this build over the budget (the exit code then is 1).
BenchDoc runMemoryBench(const MemoryBenchOptions& o);

// Each reference kind's cost and own error in the config's scene at a small frame: µs per
// object pixel at kReferenceQuality (precompute excluded: what the app waits for a pixel),
// beside the technique's CPU twin in the same run, and the own error (kCheckQuality on the
// lattice, as the sweep measures it). The speed goal lives here, not in a timed test.
struct ReferencesBenchOptions {
  std::string config = dataDir() + "/config/default.toml", env;
  std::vector<std::string> techniques;  // empty: one technique per reference kind (references_bench.cpp)
  int width = 192, height = 108, runs = 3;
  static constexpr const char* kName = "references";
  static constexpr const char* kAbout = "each kind of reference's cost per object pixel and own error, beside its CPU twin's cost";
  BenchFlags flags() {
    return {BenchFlag{"--config,-c", &config, "config for the scene"},
            BenchFlag{"--env,-e", &env, "environment (default: the config's)"}.noDefault(),
            BenchFlag{"--techniques,-t", &techniques, "techniques with a reference, as configured (default: one per reference kind)"}.noDefault(),
            BenchFlag{"--width", &width}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--height", &height}.within(limits::kMinFrameSide, limits::kMaxFrameSide),
            BenchFlag{"--runs", &runs, "CPU-twin frames timed (median)"}.within(1, 1000)};
  }
};
BenchDoc runReferencesBench(const ReferencesBenchOptions& o);

}  // namespace shadelab::report
