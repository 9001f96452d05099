// The flags every scene command shares (render, compare, eval, scene): a config and the keys a
// flag may override, loaded the one way (config/config.h).
#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <utility>
#include <vector>

#include "config/config.h"
#include "core/backends.h"
#include "core/error.h"
#include "core/paths.h"
#include "render/job.h"
#include "technique/registry.h"

namespace shadelab::cli {

inline std::string defaultConfigPath() { return shadelab::dataDir() + "/config/default.toml"; }

struct SceneFlags {
  std::string config = defaultConfigPath();
  std::string technique, env, backend, size, object;
  std::vector<std::string> sets;
  std::vector<std::pair<const char*, CLI::Option*>> given;  // flags whose value must not be empty

  void add(CLI::App* app, bool withBackend = true) {
    given.emplace_back("--config", app->add_option("--config,-c", config, "TOML config (default: the lab's config/default.toml)"));
    given.emplace_back("--technique", app->add_option("--technique,-t", technique, "technique name, or 'all' (see `shadelab list`)"));
    given.emplace_back("--env", app->add_option("--env,-e", env, "environment map (equirectangular, 2:1), overrides environment.file"));
    if (withBackend) given.emplace_back("--backend", app->add_option("--backend,-b", backend, backendNames(Backends::Config, " | ")));
    given.emplace_back("--size", app->add_option("--size,-s", size, "output size WxH, e.g. 1280x720"));
    given.emplace_back("--object", app->add_option("--object", object, "sphere | plane | torus"));
    app->add_option("--set", sets, "override any config key: --set camera.fov_y=60 (TOML value syntax)");
  }

  LabConfig load() const {
    // A flag given with an empty value is an error, not "use the config's" (-t '' rendered the default).
    for (const auto& [name, opt] : given)
      for (const std::string& r : opt->results())
        if (r.find_first_not_of(" \t") == std::string::npos) throw Error(std::string(name) + " was given an empty value");
    std::vector<std::string> o = flagOverrides({technique, env, backend, object, size});
    o.insert(o.end(), sets.begin(), sets.end());
    return loadConfig(config, o, registryCatalog());
  }
};

// The techniques the config names: its one, or every one for "all".
inline std::vector<const Technique*> selected(const LabConfig& c) {
  std::vector<const Technique*> out;
  if (c.technique == "all")
    for (const Technique& t : techniques()) out.push_back(&t);
  else
    out.push_back(&findTechnique(c.technique));
  return out;
}

// The one config -> job path (render/job.h), with the reference's quality for this command.
inline RenderJob jobFor(const LabConfig& c, const Technique& t, const Environment& env, int referenceQuality = 1) {
  RenderJob j = jobFromConfig(c, t, env);
  j.referenceQuality = referenceQuality;
  return j;
}

}  // namespace shadelab::cli
