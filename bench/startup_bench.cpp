// Start-up benchmark: each command's wall time (median of --runs, each a fresh process) and peak
// resident memory (wait4's ru_maxrss) against a C program that does nothing, and `render` of one
// technique at 64x36 against decoding its environment EXR in-process. --before BIN runs another
// shadelab binary (e.g. main's) in the same run, interleaved, for before/after figures. Then the
// peak memory of `prefilter` and of the glossy techniques' renders against the bytes they must
// hold (source + chain).
// Run: build/shadelab-startup-bench [--runs 15] [--before /path/to/old/shadelab]
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/error.h"
#include "core/image.h"

extern char** environ;
using namespace shadelab;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct Sample {
  double ms = 0, cpuMs = 0;  // wall; user + system (what a shared machine's load does not inflate)
  long rssKb = 0;
};

// One fresh process, stdout and stderr to /dev/null; throws when it fails.
Sample runOnce(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const auto t0 = Clock::now();
  const int rc = posix_spawn(&pid, a[0], &fa, nullptr, a.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw Error(argv[0] + ": cannot start (" + std::strerror(rc) + ")");
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const std::string& s : argv) cmd += s + " ";
    throw Error("command failed (status " + std::to_string(status) + "): " + cmd);
  }
  const double cpu = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
  return {ms, cpu, ru.ru_maxrss};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Stats {
  double ms = 0;
  double rssMb = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadelab start-up benchmark"};
  int runs = 15;
  std::string before, env = std::string(SHADELAB_SOURCE_DIR) + "/media/world/city.exr";
  app.add_option("--runs", runs, "processes per command (median)")->capture_default_str();
  app.add_option("--before", before, "another shadelab binary to time in the same run (e.g. main's)");
  app.add_option("--env", env, "environment for eval/render and the decode figure")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const fs::path here = fs::read_symlink("/proc/self/exe").parent_path();
    const std::string after = (here / "shadelab").string(), noop = (here / "shadelab-noop").string();
    const std::string out = (fs::temp_directory_path() / ("shadelab-startup-" + std::to_string(getpid()))).string();
    fs::create_directories(out);
    struct Cmd {
      std::string label;
      std::vector<std::string> args;
    };
    const std::vector<Cmd> cmds = {
        {"--help", {"--help"}},
        {"list", {"list"}},
        // lambert reads no environment (its registry row): eval leaves the file alone.
        {"eval lambert (analytic)", {"eval", "-t", "lambert", "--normal", "0,1,0", "--env", env}},
        {"eval lambert-directional", {"eval", "-t", "lambert-directional", "--normal", "0,1,0", "--env", env}},
        {"render 64x36 cpu", {"render", "-t", "equirect-mirror", "--size", "64x36", "--backend", "cpu", "--env", env, "-o", out + "/cpu.png"}},
        {"render 64x36 osmesa", {"render", "-t", "equirect-mirror", "--size", "64x36", "--backend", "osmesa", "--env", env, "-o", out + "/gl.png"}},
    };
    std::vector<std::string> bins = {after};
    if (!before.empty()) bins.insert(bins.begin(), before);
    // samples[bin][cmd]; the noop separately. Round-robin so that load changes hit all alike.
    std::vector<std::vector<std::vector<double>>> ms(bins.size(), std::vector<std::vector<double>>(cmds.size()));
    std::vector<std::vector<std::vector<double>>> cpuMs = ms;
    std::vector<std::vector<long>> rss(bins.size(), std::vector<long>(cmds.size(), 0));
    std::vector<double> noopMs, noopCpu;
    long noopRss = 0;
    for (int r = 0; r < runs + 1; ++r) {  // run 0 warms the page cache and is dropped
      const Sample n = runOnce({noop});
      if (r > 0) noopMs.push_back(n.ms), noopCpu.push_back(n.cpuMs), noopRss = std::max(noopRss, n.rssKb);
      for (size_t b = 0; b < bins.size(); ++b)
        for (size_t c = 0; c < cmds.size(); ++c) {
          std::vector<std::string> a = {bins[b]};
          a.insert(a.end(), cmds[c].args.begin(), cmds[c].args.end());
          const Sample s = runOnce(a);
          if (r > 0) ms[b][c].push_back(s.ms), cpuMs[b][c].push_back(s.cpuMs), rss[b][c] = std::max(rss[b][c], s.rssKb);
        }
    }
    // The environment's decode, in this process (the codec the binary uses), median of runs.
    std::vector<double> dec, decCpu;
    auto selfCpuMs = [] {
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      return (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
    };
    for (int r = 0; r < runs; ++r) {
      const double c0 = selfCpuMs();
      const auto t0 = Clock::now();
      const Image img = readImage(env);
      dec.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      decCpu.push_back(selfCpuMs() - c0);
    }
    const double decodeMs = median(dec), decodeCpu = median(decCpu), noopMed = median(noopMs);
    std::printf("start-up: median of %d fresh processes each, peak RSS (wait4 ru_maxrss); %ld online CPUs\n", runs,
                sysconf(_SC_NPROCESSORS_ONLN));
    std::printf("baseline: a C program that does nothing: %.2f ms wall, %.2f ms CPU, %.1f MB\n", noopMed, median(noopCpu),
                noopRss / 1024.0);
    std::printf("decode %s in-process (OpenEXR): %.2f ms wall, %.2f ms CPU\n\n", env.c_str(), decodeMs, decodeCpu);
    std::printf("%-26s", "command");
    for (size_t b = 0; b < bins.size(); ++b)
      std::printf(" | %-6s wall ms  cpu ms     MB", bins.size() > 1 && b == 0 ? "before" : "after");
    std::printf(" | after/noop | after/decode (wall, CPU)\n");
    for (size_t c = 0; c < cmds.size(); ++c) {
      std::printf("%-26s", cmds[c].label.c_str());
      for (size_t b = 0; b < bins.size(); ++b)
        std::printf(" | %14.1f %7.1f %6.1f", median(ms[b][c]), median(cpuMs[b][c]), rss[b][c] / 1024.0);
      const double a = median(ms.back()[c]), ac = median(cpuMs.back()[c]);
      std::printf(" | %9.1fx | %6.2fx %6.2fx\n", a / noopMed, a / decodeMs, ac / decodeCpu);
    }

    // Peak memory of the glossy chain makers against what they must hold: the decoded source
    // and the chain (256^2 base, 8 levels), by wait4's ru_maxrss; time alongside (median).
    const Image srcImg = readImage(env);
    const double srcMb = srcImg.pixels.size() * sizeof(glm::vec3) / 1048576.0;
    double cubeChain = 0, mapChain = 0;
    for (int k = 0; k < 8; ++k) cubeChain += 6.0 * (256 >> k) * (256 >> k), mapChain += 2.0 * (256 >> k) * (256 >> k);
    cubeChain *= sizeof(glm::vec3) / 1048576.0, mapChain *= sizeof(glm::vec3) / 1048576.0;
    // `bench` of a glossy technique also holds its reference's texel list (glossy::Source, 56
    // bytes a texel) over the map upsampled 2x for the reference's own check (quality 4), with
    // that upsampled map: 4 W H (56 + 12) bytes; its largest chain is its sweep's 256^2 at 7 levels.
    const double checkListMb = 4.0 * srcImg.pixels.size() * (56 + 12) / 1048576.0;
    double cubeSweep = 0, mapSweep = 0;
    for (int k = 0; k < 7; ++k) cubeSweep += 6.0 * (256 >> k) * (256 >> k), mapSweep += 2.0 * (256 >> k) * (256 >> k);
    cubeSweep *= sizeof(glm::vec3) / 1048576.0, mapSweep *= sizeof(glm::vec3) / 1048576.0;
    struct MemCmd {
      std::string label;
      std::vector<std::string> args;
      double chainMb, extraMb = 0;  // held = source + chain + extra
      int runs = 0;                 // 0: memRuns
    };
    const std::vector<MemCmd> mem = {
        {"prefilter 256^2 x 8 (fast)", {"prefilter", "--env", env, "--size", "256", "--levels", "8", "-o", out + "/pf"}, cubeChain},
        {"render glossy-cube cpu 64x36", {"render", "-t", "glossy-cube", "--backend", "cpu", "--size", "64x36", "--env", env,
                                          "--set", "params.glossy-cube.size=256", "--set", "params.glossy-cube.levels=8", "-o", out + "/gc.png"}, cubeChain},
        {"render glossy-map cpu 64x36", {"render", "-t", "glossy-map", "--backend", "cpu", "--size", "64x36", "--env", env,
                                         "--set", "params.glossy-map.size=256", "--set", "params.glossy-map.levels=8", "-o", out + "/gm.png"}, mapChain},
        {"render glossy-cube osmesa 64x36", {"render", "-t", "glossy-cube", "--backend", "osmesa", "--size", "64x36", "--env", env,
                                             "--set", "params.glossy-cube.size=256", "--set", "params.glossy-cube.levels=8", "-o", out + "/gc2.png"}, cubeChain},
        {"render glossy-map osmesa 64x36", {"render", "-t", "glossy-map", "--backend", "osmesa", "--size", "64x36", "--env", env,
                                            "--set", "params.glossy-map.size=256", "--set", "params.glossy-map.levels=8", "-o", out + "/gm2.png"}, mapChain},
        {"bench glossy-cube 64x36 (+ref list)", {"bench", "-t", "glossy-cube", "--backends", "osmesa", "--size", "64x36", "--frames", "1",
                                                 "--no-report", "--no-cache", "--env", env, "-o", out + "/bc"}, cubeSweep, checkListMb, 1},
        {"bench glossy-map 64x36 (+ref list)", {"bench", "-t", "glossy-map", "--backends", "osmesa", "--size", "64x36", "--frames", "1",
                                                "--no-report", "--no-cache", "--env", env, "-o", out + "/bm"}, mapSweep, checkListMb, 1},
    };
    const int memRuns = std::max(3, runs / 3);
    std::printf("\npeak memory, median time of %d runs (bench: 1); held = decoded source (%.1f MB) + chain (+ the reference's\n"
                "texel list for bench); GL rows include the driver (llvmpipe maps LLVM: ~85 MB)\n", memRuns, srcMb);
    std::printf("%-32s", "command");
    for (size_t b = 0; b < bins.size(); ++b) std::printf(" | %-6s ms   MB  x held", bins.size() > 1 && b == 0 ? "before" : "after");
    std::printf("\n");
    for (const MemCmd& m : mem) {
      std::printf("%-32s", m.label.c_str());
      for (const std::string& bin : bins) {
        std::vector<std::string> a = {bin};
        a.insert(a.end(), m.args.begin(), m.args.end());
        std::vector<double> t;
        long peak = 0;
        for (int r = 0; r < (m.runs > 0 ? m.runs : memRuns); ++r) {
          const Sample x = runOnce(a);
          t.push_back(x.ms), peak = std::max(peak, x.rssKb);
        }
        std::printf(" | %6.0f %6.1f %5.2fx", median(t), peak / 1024.0, peak / 1024.0 / (srcMb + m.chainMb + m.extraMb));
      }
      std::printf("   (chain %.1f MB%s)\n", m.chainMb, m.extraMb > 0 ? (", reference list " + std::to_string(int(m.extraMb + 0.5)) + " MB").c_str() : "");
    }
    fs::remove_all(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
