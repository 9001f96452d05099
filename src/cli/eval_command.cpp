#include "cli/eval_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/cache_flags.h"
#include "cli/domain_json.h"
#include "cli/scene_flags.h"
#include "core/error.h"
#include "core/limits.h"
#include "render/frame.h"
#include "render/job.h"
#include "report/precompute_store.h"
#include "scene/band_limit.h"
#include "technique/registry.h"

namespace shadelab::cli {
using json = nlohmann::ordered_json;  // keys in the order written

namespace {

struct EvalFlags {
  SceneFlags scene;
  PrecomputeCacheFlags cache;
  std::string normal, view, dirs;
  bool json = false;
};

glm::vec3 parseVec3(const std::string& s, const std::string& flag) {
  return limits::direction(flag + " " + limits::echo(s), limits::parseVec3(s, flag));
}

int cmdEval(const EvalFlags& flags) {
  const SceneFlags& f = flags.scene;
  const std::string &normal = flags.normal, &view = flags.view, &dirsFile = flags.dirs;
  const bool asJson = flags.json;
  const LabConfig c = f.load();
  if (c.technique == "all") throw Error("eval takes one technique (--technique NAME)");
  const Technique& t = findTechnique(c.technique);
  std::vector<glm::vec3> normals;
  if (!normal.empty()) normals.push_back(parseVec3(normal, "--normal"));
  if (!dirsFile.empty()) {
    const std::vector<glm::vec3> d = limits::readDirsFile(dirsFile);
    if (d.empty()) throw Error(dirsFile + ": no directions in it (one 'x y z' a line)");
    normals.insert(normals.end(), d.begin(), d.end());
  }
  if (normals.empty()) throw Error("eval needs --normal x,y,z or --dirs FILE");
  const std::optional<glm::vec3> v = view.empty() ? std::nullopt : std::optional(parseVec3(view, "--view"));
  // The file is opened only when the technique reads it (an analytic one starts in milliseconds).
  const Environment env = t.environment.needed(c.params.at(t.name)) ? loadEnvironment(c.environment) : placeholderEnvironment(t.name);
  RenderJob job = jobFor(c, t, env);
  const Precomputed pre = report::PrecomputeStore(flags.cache.folder()).get(job).pre;  // the folder render and bench read too
  // A visualisation (sh-basis) reports its signed value, not the colour it shows.
  const CpuShader shade = (t.value ? t.value : t.cpu)(ShadeInputs{job.params, pre, env, shadedLights(job)});
  json results = json::array();
  for (const glm::vec3& n : normals) {
    Surface s{};
    s.position = glm::vec3(0.0f);
    s.normal = n;
    s.view = v.value_or(n);  // default: seen head-on
    const glm::vec3 value = shade(s);
    limits::checkFinite(std::vector<glm::dvec3>{glm::dvec3(value)}, t.name + " at n = " + vec3Json(n).dump());
    json outside = json::array();
    for (const DomainHit& h : domainHits(t, job.params, job.lights, s)) outside.push_back(domainJson(*h.domainCase, h.light, job.lights));
    results.push_back({{"technique", t.name}, {"quantity", t.value ? "value" : quantityName(t.quantity)}, {"normal", vec3Json(n)},
                       {"view", vec3Json(s.view)}, {"value", vec3Json(value)}, {"outside_domain", outside}});
  }
  if (asJson) {
    std::cout << (dirsFile.empty() && results.size() == 1 ? results[0] : results).dump(2) << "\n";
  } else {
    for (const json& r : results) {
      std::printf("%s %s n=(%g, %g, %g) v=(%g, %g, %g): %g %g %g\n", t.name.c_str(), r["quantity"].get<std::string>().c_str(),
                  double(r["normal"][0]), double(r["normal"][1]), double(r["normal"][2]), double(r["view"][0]),
                  double(r["view"][1]), double(r["view"][2]), double(r["value"][0]), double(r["value"][1]),
                  double(r["value"][2]));
      for (const json& o : r["outside_domain"])
        std::printf("  outside its domain (light %d, %s): %s: %s\n", o["light"].get<int>(), o["kind"].get<std::string>().c_str(),
                    o["case"].get<std::string>().c_str(), o["reason"].get<std::string>().c_str());
    }
  }
  return 0;
}

}  // namespace

void addEvalCommand(CLI::App& app, Subcommands& subs) {
  auto f = std::make_shared<EvalFlags>();
  SceneFlags& ef = f->scene;
  auto* eval = app.add_subcommand("eval", "evaluate a technique's CPU twin for given directions");
  ef.add(eval, false);
  eval->add_option("--normal,-n", f->normal, "surface normal x,y,z");
  eval->add_option("--view,-v", f->view, "view vector x,y,z, towards the eye (default: the normal)");
  eval->add_option("--dirs", f->dirs, "file of normals, one 'x y z' per line");
  eval->add_flag("--json", f->json, "print JSON");
  f->cache.add(eval);
  subs.push_back({eval, [f] { return cmdEval(*f); }});
}

}  // namespace shadelab::cli
