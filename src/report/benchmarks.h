// The benchmarks beside the speed/accuracy sweep, run as `shadelab bench <name>` (cli/bench.cpp):
// each prints its tables and, with json set, writes them in the one schema of report/bench_doc.h.
// Their sweeps come from the registry (ParamSpec::sweep), never from lists of their own; ratios
// are taken within one run (the machine is shared and noisy); times are medians (core/timing.h).
#pragma once
#include <string>
#include <vector>

namespace shadelab::report {

inline std::string mediaFile(const std::string& relative) { return std::string(SHADELAB_SOURCE_DIR) + "/media/" + relative; }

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
// texels with and without the cross-face filter; each level's settings, time against error.
struct GlossyBenchOptions {
  int size = 256, levels = 8, samples = 200, runs = 3;
  double maxError = 0.005;  // the budget the level table marks its choice for (README's example)
  std::string env = mediaFile("world/city.exr"), json;
};
int runGlossyBench(const GlossyBenchOptions& o);

// Each command's start-up (fresh processes: wall, CPU, peak memory) against a C program that
// does nothing and against decoding the environment in a fresh child; optionally another binary in the
// same run; then the glossy chain makers' peak memory against what they must hold.
struct StartupBenchOptions {
  int runs = 15;
  bool memory = true;
  std::string before, env = mediaFile("world/city.exr"), json;
};
int runStartupBench(const StartupBenchOptions& o);

}  // namespace shadelab::report
