// The precompute store's flags every command that makes precomputes shares (render, compare,
// eval, advise, bench), so that they all name the one folder (report/precompute_store.h) the same way.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "report/precompute_store.h"

namespace shadelab::cli {

struct PrecomputeCacheFlags {
  std::string dir;
  bool none = false;

  // noCacheHelp: what --no-cache does for this command (bench's also renders every reference again).
  void add(CLI::App* app, const std::string& noCacheHelp = "make every precompute again and keep none") {
    app->add_option("--precompute-cache", dir,
                    "folder for precomputes kept between runs, shared by render, compare, eval, advise and bench (default: "
                    "$SHADELAB_PRECOMPUTE_CACHE, else $XDG_CACHE_HOME/shadelab/precompute-cache, else "
                    "~/.cache/shadelab/precompute-cache)");
    app->add_flag("--no-cache", none, noCacheHelp);
  }
  // The store's folder; "" with --no-cache (none).
  std::string folder() const { return none ? "" : report::precomputeCacheDir(dir); }
};

}  // namespace shadelab::cli
