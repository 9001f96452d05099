// libFuzzer harness: the config loader with --set overrides (config/config.cpp). Input: a TOML
// file, then optionally "\n%%\n" and one override per line. Any Error is a clean refusal; any
// other exception, a crash, or a loaded config with a non-finite or out-of-range value is a bug.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

#include "config/config.h"
#include "core/error.h"
#include "core/limits.h"

using namespace shadelab;

namespace {
const std::vector<ParamSpec>& specs() {
  static const std::vector<ParamSpec> s = {
      ParamSpec::real("f", 0.5f, -0.999, 1, "", "a float with a fractional minimum"),
      ParamSpec::integer("order", 3, 1, 10, "", "an int"),
      ParamSpec::flag("clamp", false, "a bool"),
      ParamSpec::color("tint", glm::vec3(1), 0, 1, "", "a colour"),
      ParamSpec::direction("dir", glm::vec3(0, 1, 0), "a direction"),
      ParamSpec::choice("window", {"none", "hann", "lanczos"}, 0, "a choice")};
  return s;
}
TechniqueCatalog catalog() {
  TechniqueCatalog c;
  c.specs = [](const std::string& n) -> const std::vector<ParamSpec>* { return n == "tech" ? &specs() : nullptr; };
  c.names = {"tech"};
  return c;
}
void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_config: loaded a config with %s\n", what);
    std::abort();
  }
}
bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const size_t cut = in.find("\n%%\n");
  std::vector<std::string> overrides;
  if (cut != std::string::npos) {
    size_t p = cut + 4;
    while (p <= in.size()) {
      size_t e = in.find('\n', p);
      if (e == std::string::npos) e = in.size();
      if (e > p) overrides.push_back(in.substr(p, e - p));
      p = e + 1;
    }
  }
  static const std::string path = "/tmp/shadelab-fuzz-config-" + std::to_string(getpid()) + ".toml";
  std::ofstream(path, std::ios::binary) << in.substr(0, cut);
  try {
    const LabConfig c = loadConfig(path, overrides, catalog());
    check(finite(c.camera.position) && finite(c.camera.target), "a non-finite camera");
    check(limits::positionProblem(c.camera.position).empty(), "a camera out of bounds");
    check(std::isfinite(c.camera.fovY) && c.camera.fovY >= 1 && c.camera.fovY <= 170, "a bad fov");
    check(c.output.width >= 8 && c.output.width <= 8192 && c.output.height >= 8 && c.output.height <= 8192, "a bad size");
    check(std::isfinite(c.environment.rotation) && std::isfinite(c.environment.exposure), "a non-finite environment");
    for (const auto& [k, o] : c.objects)
      check(finite(o.center) && std::isfinite(o.radius) && std::isfinite(o.minorRadius), "a non-finite object");
    for (const Light& l : c.lights)
      check(finite(l.position) && finite(l.direction) && finite(l.emission) && std::isfinite(l.radius), "a non-finite light");
    for (const auto& [t, values] : c.params)
      for (const ParamSpec& s : specs()) {
        const ParamValue& v = values.all().at(s.name);
        check(s.check(v).empty(), "a parameter that fails its own check");
        if (auto f = std::get_if<glm::vec3>(&v)) check(finite(*f), "a non-finite vector parameter");
      }
  } catch (const Error& e) {
    const std::string line = limits::oneLine(e.what());
    check(line.find('\n') == std::string::npos && line.size() < 1000, "an error that is not one short line");
  }
  return 0;
}
