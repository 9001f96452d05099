// The benchmarks beside the speed/accuracy sweep, run as `shadelab bench <name>` (cli/bench.cpp):
// each prints its tables and, with json set, writes them in the one schema of report/bench_doc.h.
// A technique's parameter values come from the registry (ParamSpec::sweep, report/sweep.h); what
// no parameter holds (SH orders, roughness x n.v, a light's angle or elevation) is an option
// below with its default, set by a flag. Ratios are taken within one run (the machine is shared
// and noisy); times are medians (core/timing.h).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "core/limits.h"
#include "core/paths.h"

namespace shadelab::report {

inline std::string mediaFile(const std::string& relative) { return shadelab::dataDir() + "/media/" + relative; }

// Every technique's GL frame against a trivial full-screen shader and a background-only frame,
// and its CPU twin on the same frame.
struct FrameBenchOptions {
  int width = 1280, height = 720, frames = 15, cpuFrames = 5, warmup = 3;
  std::vector<std::string> backends{"osmesa", "egl"};
  std::string env = mediaFile("world/city.exr"), json;
};
int runFrameBench(const FrameBenchOptions& o);

// The lighting techniques with an exact reference, under the default light rig: error against
// it over the object's pixels at each registry sweep value, GL and CPU frame time; the seed's
// sphere-light formula against the exact one as the light sinks below the horizon.
struct LightsBenchOptions {
  int width = 320, height = 180, frames = 9, cpuFrames = 3;
  std::string backend = "osmesa", json;
  std::vector<std::string> objects{"sphere", "plane"};
};
int runLightsBench(const LightsBenchOptions& o);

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
  std::string json;
};
int runIrradianceBench(const IrradianceBenchOptions& o);

// SH projection time against order: direct float and double sums and the FFT azimuthal sums,
// on the map and on it upsampled to 4096 wide, against streaming the same texels once.
struct ShBenchOptions {
  int runs = 5, threads = 0;
  std::vector<int> orders{1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
  bool cpuTime = false;
  std::string env = mediaFile("world/city.exr"), json;
};
int runShBench(const ShBenchOptions& o);

// The glossy prefilter's fast path (a size^2 cube, levels levels, Phong and Gauss lobes): its time
// and its error against brute force over the full-resolution source, per level; the face-edge
// texels with and without the cross-face filter; each level's settings, time against error; the
// GGX chain of the same size by FIS against the exact convolution, in the same run.
struct GlossyBenchOptions {
  int size = 256, levels = 8, samples = 200, runs = 3, ggxSamples = 64;
  double maxError = 0.005;  // the budget the level table marks its choice for (the level table's default)
  std::string env = mediaFile("world/city.exr"), json;
};
int runGlossyBench(const GlossyBenchOptions& o);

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
  std::string json;
};
int runSplitSumBench(const SplitSumBenchOptions& o);

// GGX specular from one rect or sphere light by each shipped approximation (LTC: exact clip or
// clipless, 64^2 or 32^2, float or half; Karis at c = 1/3 and 1/2, renormalised or not; the point
// at the centre) against the exact integral over the light, over roughness x view x elevation on
// the plane and the sphere; each one's GL frame against a point light's in the same run.
struct AreaLightsBenchOptions {
  std::vector<double> roughness{0.05, 0.15, 0.4, 1.0};
  std::vector<double> views{45, 10};  // the camera's elevation over the plane, degrees
  std::vector<std::string> elevations{"above", "grazing", "straddling"};
  std::vector<std::string> objects{"plane", "sphere"};
  std::vector<std::string> lights{"rect", "sphere"};
  int width = 64, height = 36, frames = 9, timeWidth = 640, timeHeight = 360;  // the exact integral: ~1 ms a pixel
  std::string backend = "osmesa", cache, json;  // backend "none": no frame times
};
// rows (optional): the benchmark's rows, for the advisor (cli/bench.cpp `advise --kind area-lights`).
int runAreaLightsBench(const AreaLightsBenchOptions& o, nlohmann::ordered_json* rows = nullptr);

// Each command's start-up (fresh processes: wall, CPU, peak memory) against a C program that
// does nothing and against decoding the environment in a fresh child; optionally another binary in the
// same run; then the glossy chain makers' peak memory against what they must hold.
struct StartupBenchOptions {
  int runs = 15;
  bool memory = true;
  double timeLimitS = limits::kStartupTimeLimitS;  // per child: the slowest command takes ~10 s on a loaded machine
  std::string before, env = mediaFile("world/city.exr"), json;
};
int runStartupBench(const StartupBenchOptions& o);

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
  std::string before, env, json;  // env empty: an 8192 x 4096 map made for the run
};
int runMemoryBench(const MemoryBenchOptions& o);

// Each reference kind's cost and own error in the config's scene at a small frame: µs per
// object pixel at kReferenceQuality (precompute excluded: what the app waits for a pixel),
// beside the technique's CPU twin in the same run, and the own error (kCheckQuality on the
// lattice, as the sweep measures it). The speed goal lives here, not in a timed test.
struct ReferencesBenchOptions {
  std::string config = dataDir() + "/config/default.toml", env, json;
  std::vector<std::string> techniques;  // empty: one technique per reference kind (references_bench.cpp)
  int width = 192, height = 108, runs = 3;
};
int runReferencesBench(const ReferencesBenchOptions& o);

}  // namespace shadelab::report
