#include "cli/bench_peers_command.h"
#include "cli/validators.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "config/config.h"
#include "core/error.h"
#include "core/limits.h"
#include "core/paths.h"
#include "core/process.h"

namespace shadelab::cli {
namespace {

namespace fs = std::filesystem;

struct PeersFlags {
  std::string out = "out/report", size = "160x90";
  std::vector<std::string> roughness = {"0.1", "0.4", "0.8"}, elevation, lights;
  bool noReport = false;
};

// three.js renders in headless Chromium (bench/peers/run.py; the pinned npm copy, setup.sh --peers)
// and is measured by this binary and shadelab-web-tool beside it: both found next to this one.
int runPeers(const PeersFlags& f) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("bench peers: cannot find this program's own path (/proc/self/exe)");
  const fs::path tool = self.parent_path() / "shadelab-web-tool";
  if (!fs::exists(tool, ec)) throw Error("bench peers: " + tool.string() + " is missing (it is built beside shadelab)");
  int w = 0, h = 0;
  parseSizeFlag(f.size, "--size", w, h, /*positive=*/true);
  const fs::path dir = fs::path(f.out) / "peers";
  std::vector<std::string> argv = {"/usr/bin/python3", shadelab::dataDir() + "/bench/peers/run.py", self.string(), tool.string(),
                                   "--out", dir.string(), "--size", f.size};
  const auto list = [&](const char* flag, const std::vector<std::string>& v) {
    if (v.empty()) return;
    argv.push_back(flag);
    argv.insert(argv.end(), v.begin(), v.end());
  };
  list("--roughness", f.roughness);
  list("--elevation", f.elevation);
  list("--lights", f.lights);
  ChildOptions peers{limits::kPeersTimeLimitS};
  peers.quietStdout = false;  // its table, cell by cell
  const ChildResult r = runChild(argv, peers);
  if (!r.ok()) {
    const std::string last = r.lastErrorLine();
    throw Error("bench peers: bench/peers/run.py " + r.status() + (last.empty() ? " (its reason is printed above)" : ": " + last));
  }
  // The report draws the peers' chart from OUT/peers/peers.json: drawn again where a bench run is.
  if (!f.noReport && fs::exists(fs::path(f.out) / "bench.json", ec)) {
    const ChildResult rep =
        runChild({"/usr/bin/python3", shadelab::dataDir() + "/bench/report.py", f.out}, ChildOptions{limits::kReportTimeLimitS});
    if (!rep.ok()) throw Error(f.out + ": the report step (bench/report.py) " + rep.status() + ": " + rep.lastErrorLine());
    std::printf("wrote %s/index.html with the peers' chart\n", f.out.c_str());
  }
  return 0;
}

}  // namespace

void addBenchPeersCommand(CLI::App& bench, Subcommands& out) {
  auto f = std::make_shared<PeersFlags>();
  auto* p = bench.add_subcommand("peers", "three.js (MeshStandardMaterial under RectAreaLight, PMREM, LightProbe) against the "
                                          "lab's reference over roughness x view, beside the lab's ltc, ggx-split-sum and sh-irradiance");
  p->add_option("--out,-o", f->out, "report folder: writes OUT/peers/peers.json and .csv, and redraws OUT's report")
      ->capture_default_str();
  p->add_option("--size", f->size, "frame size WxH")->capture_default_str();
  p->add_option("--roughness", f->roughness, "roughness values (rect and pmrem)")->capture_default_str();
  p->add_option("--elevation", f->elevation, "camera elevations, degrees (default: the config's and 45)");
  p->add_option("--lights", f->lights, "rect | pmrem | probe (default: all three)");
  p->add_flag("--no-report", f->noReport, "the figures only, the report not redrawn");
  out.push_back({p, [f] { return runPeers(*f); }});
}

}  // namespace shadelab::cli
