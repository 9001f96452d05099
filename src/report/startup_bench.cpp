#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/progress.h"
#include "core/timing.h"
#include "core/error.h"
#include "core/image.h"
#include "core/limits.h"
#include "core/process.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"

namespace shadelab::report {
namespace fs = std::filesystem;

namespace {

struct Sample {
  double ms = 0, cpuMs = 0;  // wall; user + system (what a shared machine's load does not inflate)
  long rssKb = 0;
};

// One fresh process, stdout and stderr to /dev/null; throws when it fails or runs past the
// limit (a --before program that never ends is killed and named).
Sample runOnce(const std::vector<std::string>& argv, double limitS) {
  const ChildResult r = runChild(argv, ChildOptions{limitS, true, true});
  if (!r.ok()) {
    std::string cmd;
    for (const std::string& s : argv) cmd += (cmd.empty() ? "" : " ") + s;
    const std::string last = r.lastErrorLine();
    throw Error(limits::echo(cmd) + ": " + r.status() + (last.empty() ? "" : " (" + last + ")"));
  }
  return {r.wallMs, r.cpuMs, r.peakRssKb};
}

// Waits for a forked child: its wall time since t0, CPU time and peak memory.
Sample waitFor(pid_t pid, double t0, const std::string& what) {
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  const double ms = wallMs() - t0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw Error(what + " failed (status " + std::to_string(status) + ")");
  const double cpu = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 + (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
  return {ms, cpu, ru.ru_maxrss};
}

// Decoding file in a fresh forked child, as a fresh process pays it.
Sample decodeInChild(const std::string& file) {
  const double t0 = wallMs();
  const pid_t pid = fork();
  if (pid < 0) throw Error(std::string("cannot fork for the decode (") + std::strerror(errno) + ")");
  if (pid == 0) {
    try {
      readImage(file);
      _exit(0);
    } catch (...) {
      _exit(1);
    }
  }
  return waitFor(pid, t0, "decoding " + file);
}

double chainMb(int size, int levels, int faces) {
  double texels = 0;
  for (int k = 0; k < levels; ++k) texels += double(faces) * (size >> k) * (size >> k);
  return texels * sizeof(glm::vec3) / 1048576.0;
}

struct Cmd {
  std::string label;
  std::vector<std::string> args;
};

struct MemCmd {
  std::string label;
  std::vector<std::string> args;
  double chainMb, extraMb = 0;  // held = source + chain + extra
  int runs = 0;                 // 0: memRuns
};

// Peak memory of the glossy chain makers against what they must hold: the decoded source and
// the chain (256^2 base, 8 levels), each command a fresh process of each binary.
void measureGlossyMemory(const StartupBenchOptions& o, const std::vector<std::string>& bins, const std::string& out, BenchDoc& doc) {
  const std::string& env = o.env;
  auto binName = [&](size_t b) { return bins.size() > 1 && b == 0 ? "before" : "after"; };
  // `bench` of a glossy technique also holds its reference's texel list (glossy::Source, 56 bytes
  // a texel) over the map upsampled 2x for the reference's own check (quality 4), with that map:
  // 4 W H (56 + 12) bytes; its largest chain is its sweep's 256^2 at 7 levels.
  const Image srcImg = readImage(env);
  const double srcMb = srcImg.pixels.size() * sizeof(glm::vec3) / 1048576.0;
  const double cubeChain = chainMb(256, 8, 6), mapChain = chainMb(256, 8, 2);
  const double cubeSweep = chainMb(256, 7, 6), mapSweep = chainMb(256, 7, 2);
  const double checkListMb = 4.0 * srcImg.pixels.size() * (56 + 12) / 1048576.0;
  // The seed chain for glossy-cube and glossy-map (their accurate default reads no `levels`),
  // made in the process measured (--no-cache: not read from the precompute folder).
  auto glossyRender = [&](const std::string& t, const std::string& backend, const std::string& file) {
    std::vector<std::string> cmd{"render", "-t", t, "--backend", backend, "--size", "64x36", "--env", env, "--set",
                                 "params." + t + ".size=256", "--set", "params." + t + ".levels=8", "--no-cache", "-o", out + "/" + file};
    if (t != "ggx-split-sum") cmd.insert(cmd.end() - 2, {"--set", "params." + t + ".chain='seed'"});
    return cmd;
  };
  auto glossyBench = [&](const std::string& t, const std::string& dir) {
    return std::vector<std::string>{"bench", "-t", t, "--backends", "osmesa", "--size", "64x36", "--frames", "1",
                                    "--no-report", "--no-cache", "--env", env, "-o", out + "/" + dir};
  };
  const std::vector<MemCmd> mem = {
      {"prefilter 256^2 x 8 (fast)", {"prefilter", "--env", env, "--size", "256", "--levels", "8", "-o", out + "/pf"}, cubeChain},
      {"render glossy-cube cpu 64x36", glossyRender("glossy-cube", "cpu", "gc.png"), cubeChain},
      {"render glossy-map cpu 64x36", glossyRender("glossy-map", "cpu", "gm.png"), mapChain},
      {"render glossy-cube osmesa 64x36", glossyRender("glossy-cube", "osmesa", "gc2.png"), cubeChain},
      {"render glossy-map osmesa 64x36", glossyRender("glossy-map", "osmesa", "gm2.png"), mapChain},
      {"render ggx-split-sum cpu 64x36", glossyRender("ggx-split-sum", "cpu", "gg.png"), cubeChain},
      {"bench glossy-cube 64x36 (+ref list)", glossyBench("glossy-cube", "bc"), cubeSweep, checkListMb, 1},
      {"bench glossy-map 64x36 (+ref list)", glossyBench("glossy-map", "bm"), mapSweep, checkListMb, 1},
  };
  const int memRuns = std::max(3, o.runs / 3);
  doc.notef("peak memory, median time of %d runs (bench: 1); held = decoded source (%.1f MB) + chain (+ the reference's "
            "texel list for bench); GL rows include the driver (llvmpipe maps LLVM: ~85 MB)", memRuns, srcMb);
  doc.show("memory", "the glossy commands' peak memory against what they must hold",
           {"command", "binary", "ms", "peak_rss_mb", "held_mb", "over_held"});
  for (const MemCmd& m : mem) {
    const double held = srcMb + m.chainMb + m.extraMb;
    for (size_t b = 0; b < bins.size(); ++b) {
      std::vector<std::string> a = {bins[b]};
      a.insert(a.end(), m.args.begin(), m.args.end());
      std::vector<double> t;
      long peak = 0;
      for (int r = 0; r < (m.runs > 0 ? m.runs : memRuns); ++r) {
        const Sample x = runOnce(a, o.timeLimitS);
        t.push_back(x.ms), peak = std::max(peak, x.rssKb);
      }
      doc.add("memory", {{"command", m.label}, {"binary", binName(b)}, {"ms", median(t)}, {"peak_rss_mb", peak / 1024.0},
                         {"held_mb", held}, {"over_held", peak / 1024.0 / held}});
    }
  }
}

}  // namespace

BenchDoc runStartupBench(const StartupBenchOptions& o) {
  if (o.runs < 1) throw Error("--runs must be >= 1");
  if (!o.before.empty()) {
    limits::checkInputFile(o.before, "--before's program");
    if (access(o.before.c_str(), X_OK) != 0) throw Error("--before " + limits::echo(o.before) + ": not an executable program");
  }
  const fs::path here = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string after = (here / "shadelab").string(), noop = (here / "shadelab-noop").string();
  if (!fs::exists(noop)) throw Error(noop + ": not built (cmake --build build --target shadelab-noop)");
  const std::string out = (fs::temp_directory_path() / ("shadelab-startup-" + std::to_string(getpid()))).string();
  fs::create_directories(out);
  struct Cleanup {
    std::string dir;
    ~Cleanup() { std::error_code ec; fs::remove_all(dir, ec); }
  } cleanup{out};
  const std::string& env = o.env;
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
  if (!o.before.empty()) bins.insert(bins.begin(), o.before);
  auto binName = [&](size_t b) { return bins.size() > 1 && b == 0 ? "before" : "after"; };
  BenchDoc doc("startup", "how long each command takes to start and finish, and how much memory it holds, against doing nothing");
  doc.settings() = {{"runs", o.runs}, {"before", o.before}, {"env", env}, {"memory", o.memory}};
  // samples[bin][cmd]; the noop separately. Round-robin so that load changes hit all alike.
  std::vector<std::vector<std::vector<double>>> ms(bins.size(), std::vector<std::vector<double>>(cmds.size()));
  std::vector<std::vector<std::vector<double>>> cpuMs = ms;
  std::vector<std::vector<long>> rss(bins.size(), std::vector<long>(cmds.size(), 0));
  std::vector<double> noopMs, noopCpu;
  long noopRss = 0;
  ProgressLine progress("bench startup", size_t(o.runs) + 1);
  for (int r = 0; r < o.runs + 1; ++r) {  // run 0 warms the page cache and is dropped
    const Sample n = runOnce({noop}, o.timeLimitS);
    if (r > 0) noopMs.push_back(n.ms), noopCpu.push_back(n.cpuMs), noopRss = std::max(noopRss, n.rssKb);
    for (size_t b = 0; b < bins.size(); ++b)
      for (size_t c = 0; c < cmds.size(); ++c) {
        std::vector<std::string> a = {bins[b]};
        a.insert(a.end(), cmds[c].args.begin(), cmds[c].args.end());
        const Sample s = runOnce(a, o.timeLimitS);
        if (r > 0) ms[b][c].push_back(s.ms), cpuMs[b][c].push_back(s.cpuMs), rss[b][c] = std::max(rss[b][c], s.rssKb);
      }
    progress.step(r == 0 ? "warm-up run" : "run " + std::to_string(r));
  }
  progress.finish();
  // The environment's decode as a fresh process pays it: in a forked child each run (this
  // process has decoded nothing, so the child's heap has no warm block to reuse; a decode
  // repeated in one process skips the page faults and reads 4x faster), wall and the child's CPU.
  std::vector<double> dec, decCpu;
  for (int r = 0; r < o.runs; ++r) {
    const Sample d = decodeInChild(env);
    dec.push_back(d.ms), decCpu.push_back(d.cpuMs);
  }
  const double decodeMs = median(dec), decodeCpu = median(decCpu), noopMed = median(noopMs);
  doc.notef("start-up: median of %d fresh processes each, peak RSS (wait4 ru_maxrss); %ld online CPUs", o.runs,
            sysconf(_SC_NPROCESSORS_ONLN));
  doc.show("baseline", "the baselines", {"case", "env", "ms", "process_cpu_ms", "peak_rss_mb"});
  doc.show("startup", "each command's start-up against the baselines",
           {"command", "binary", "ms", "process_cpu_ms", "peak_rss_mb", "over_noop", "over_decode", "over_decode_cpu"});
  doc.add("baseline", {{"case", "a C program that does nothing (bench/noop.c)"}, {"ms", noopMed},
                       {"process_cpu_ms", median(noopCpu)}, {"peak_rss_mb", noopRss / 1024.0}});
  doc.add("baseline", {{"case", "decoding the environment in a fresh child (fork)"}, {"env", fs::path(env).stem().string()},
                       {"ms", decodeMs}, {"process_cpu_ms", decodeCpu}});
  for (size_t c = 0; c < cmds.size(); ++c) {
    for (size_t b = 0; b < bins.size(); ++b) {
      const double w = median(ms[b][c]), cpu = median(cpuMs[b][c]);
      doc.add("startup", {{"command", cmds[c].label}, {"binary", binName(b)}, {"ms", w}, {"process_cpu_ms", cpu},
                          {"peak_rss_mb", rss[b][c] / 1024.0}, {"over_noop", w / noopMed}, {"over_decode", w / decodeMs},
                          {"over_decode_cpu", cpu / decodeCpu}});
    }
  }

  if (o.memory) measureGlossyMemory(o, bins, out, doc);
  return doc;
}

}  // namespace shadelab::report
