#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "config/config.h"
#include "core/error.h"
#include "core/image.h"
#include "core/limits.h"
#include "core/process.h"
#include "report/bench_doc.h"
#include "report/benchmarks.h"

namespace shadelab::report {
namespace fs = std::filesystem;

BenchDoc runMemoryBench(const MemoryBenchOptions& o) {
  int w = 0, h = 0, aw = 0, ah = 0;
  parseSizeFlag(o.size, "--size", w, h, true);
  parseSizeFlag(o.allSize, "--all-size", aw, ah, true);
  limits::checkOutputSize("--size " + o.size, w, h);
  limits::checkOutputSize("--all-size " + o.allSize, aw, ah);
  if (o.before.size()) {
    limits::checkInputFile(o.before, "--before's program");
    if (access(o.before.c_str(), X_OK) != 0) throw Error("--before " + limits::echo(o.before) + ": not an executable program");
  }
  const fs::path here = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string after = (here / "shadelab").string();
  const std::string tmp = (fs::temp_directory_path() / ("shadelab-memory-" + std::to_string(getpid()))).string();
  const std::string out = tmp + "/out";
  fs::create_directories(out);
  struct Cleanup {
    std::string dir;
    ~Cleanup() { std::error_code ec; fs::remove_all(dir, ec); }
  } cleanup{tmp};
  // The largest input: an 8192 x 4096 environment (the image limit), a smooth sky with a sun,
  // made for the run (the shipped maps are 1024 x 512).
  std::string env = o.env;
  if (env.empty()) {
    env = tmp + "/env-8192x4096.exr";
    Image img(8192, 4096);
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const float u = float(x) / img.width, v = float(y) / img.height;
        const float sun = (std::abs(u - 0.3f) < 0.002f && std::abs(v - 0.2f) < 0.004f) ? 5e4f : 0.0f;
        img.at(x, y) = glm::vec3(0.2f + v, 0.5f + 0.3f * u, 1.2f - v) + sun;
      }
    std::printf("writing the largest input, %s\n", env.c_str());
    writeExr(img, env);
  }

  struct Case {
    std::string label;
    std::vector<std::string> args;
    int w, h;
  };
  std::vector<Case> cases;
  for (const std::string& b : o.backends)
    cases.push_back({"render " + o.size + " " + b + " (PNG + EXR)",
                     {"render", "-t", "equirect-mirror", "--backend", b, "--size", o.size, "--env", env, "-o", out + "/one-" + b}, w, h});
  if (o.full) {
    cases.push_back({"compare " + o.size + " osmesa against cpu, heatmap", {"compare", "-t", "equirect-mirror", "--a", "osmesa", "--b", "cpu",
                     "--size", o.size, "--env", env, "-o", out + "/cmp"}, w, h});
    cases.push_back({"bench 2048x2048 (the sweep's largest frame)", {"bench", "-t", "equirect-mirror", "--backends", "osmesa", "--size", "2048x2048",
                     "--frames", "1", "--no-report", "--no-cache", "--env", env, "-o", out + "/bench"}, 2048, 2048});
    cases.push_back({"prefilter --size 2048 --levels 12", {"prefilter", "--env", env, "--size", "2048", "--levels", "12", "-o", out + "/pf"},
                     6 * 2048, 2048});
  }
  // Every technique in one run against one: the frames are written and dropped one by one.
  cases.push_back({"render -t all " + o.allSize + " cpu", {"render", "-t", "all", "--backend", "cpu", "--size", o.allSize, "--env", env, "-o", out + "/all"}, aw, ah});
  cases.push_back({"render -t equirect-mirror " + o.allSize + " cpu",
                   {"render", "-t", "equirect-mirror", "--backend", "cpu", "--size", o.allSize, "--env", env, "-o", out + "/one"}, aw, ah});

  std::vector<std::string> bins = {after};
  if (!o.before.empty()) bins.insert(bins.begin(), o.before);
  auto binName = [&](size_t b) { return bins.size() > 1 && b == 0 ? "before" : "after"; };
  BenchDoc doc("memory", "how much memory the largest renders within the limits hold, against the stated budget");
  doc.settings() = {{"size", o.size}, {"all_size", o.allSize}, {"backends", o.backends}, {"env", o.env.empty() ? "8192x4096, made for the run" : o.env},
                    {"before", o.before}, {"budget_mb", o.budgetMb}, {"full", o.full}};
  doc.notef("peak memory (wait4 ru_maxrss) of one fresh process each, against the budget of %.0f MiB (docs/limits.md)", o.budgetMb);
  doc.show("memory", "each command's peak memory against the budget",
           {"command", "binary", "frame_mb", "ms", "peak_rss_mb", "budget_mb", "within_budget"});
  int over = 0;
  for (const Case& c : cases) {
    const double frameMb = double(c.w) * c.h * 12 / 1048576.0;
    for (size_t b = 0; b < bins.size(); ++b) {
      std::vector<std::string> a = {bins[b]};
      a.insert(a.end(), c.args.begin(), c.args.end());
      const ChildResult r = runChild(a, ChildOptions{o.timeLimitS, true, true});
      const double peak = r.peakRssKb / 1024.0;
      const bool within = r.ok() && peak <= o.budgetMb;
      if (!within && binName(b) == std::string("after")) ++over;
      if (!r.ok())
        doc.note(c.label + " (" + binName(b) + ") failed: " + limits::echo(r.lastErrorLine().empty() ? r.status() : r.lastErrorLine()));
      doc.add("memory", {{"command", c.label}, {"binary", binName(b)}, {"width", c.w}, {"height", c.h}, {"ms", r.wallMs},
                         {"process_cpu_ms", r.cpuMs}, {"peak_rss_mb", peak}, {"frame_mb", frameMb}, {"budget_mb", o.budgetMb},
                         {"within_budget", within}});
      std::error_code ec;
      fs::remove_all(out, ec);
      fs::create_directories(out, ec);
    }
  }
  if (over) doc.fail(std::to_string(over) + " command(s) above the " + std::to_string(int(o.budgetMb)) + " MiB budget or failed");
  return doc;
}

}  // namespace shadelab::report
