#include "config/config_keys.h"

#include <iomanip>
#include <sstream>

#include "config/config.h"
#include "core/backends.h"
#include "core/error.h"
#include "core/limits.h"

namespace shadelab {
namespace {

// Defaults are floats: printed to float precision (0.6f as 0.6).
std::string num(float v) {
  std::ostringstream os;
  os << std::setprecision(7) << v;
  return os.str();
}
std::string vec(const glm::vec3& v) { return "[" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + "]"; }
std::string str(const std::string& s) { return "\"" + s + "\""; }

// A job's value as the cache key writes it: floats to 9 digits, so that any change shows.
std::string jv(float v) {
  std::ostringstream os;
  os << std::setprecision(9) << v;
  return os.str();
}
std::string jv(const glm::vec3& v) { return jv(v.x) + "," + jv(v.y) + "," + jv(v.z); }

using JobValue = std::function<std::string(const JobScene&)>;
// The row `c`, read from a job by f; or not read by any, for the reason given.
ConfigKey inJob(ConfigKey c, JobValue f) {
  c.jobValue = std::move(f);
  return c;
}
ConfigKey notInJob(ConfigKey c, std::string why) {
  c.notInJob = std::move(why);
  return c;
}
// A scene.<object>.<key> row: the job's object's value when it is that object, else none.
JobValue ofObject(ObjectKind k, std::function<std::string(const SceneObject&)> f) {
  return [k, f](const JobScene& j) { return j.object.kind == k ? f(j.object) : std::string(); };
}

ConfigKey key(std::string k, ConfigKeyType t, std::string def, std::string summary) {
  ConfigKey c;
  c.key = std::move(k), c.type = t, c.def = std::move(def), c.summary = std::move(summary);
  return c;
}
ConfigKey ranged(std::string k, ConfigKeyType t, std::string def, double lo, double hi, std::string unit, std::string summary,
                 double uiLo = 0, double uiHi = 0) {
  ConfigKey c = key(std::move(k), t, std::move(def), std::move(summary));
  c.min = lo, c.max = hi, c.unit = std::move(unit), c.uiMin = uiLo, c.uiMax = uiHi;
  return c;
}

std::vector<ConfigKey> makeKeys() {
  using T = ConfigKeyType;
  const OutputSettings out;
  const Camera cam;
  const EnvironmentSettings env;
  const LabConfig lab;
  using O = ObjectKind;
  const char* kDisplay = "display only: applied to the PNG, not to the radiance a frame holds";
  const char* kTable = "a table: its keys' rows";
  std::vector<ConfigKey> k{
      inJob(ranged("output.width", T::Integer, std::to_string(out.width), limits::kMinFrameSide, limits::kMaxFrameSide, "px",
                   "frame width; width x height at most " + std::to_string(limits::kMaxOutputPixels) + " pixels"),
            [](const JobScene& j) { return std::to_string(j.width); }),
      inJob(ranged("output.height", T::Integer, std::to_string(out.height), limits::kMinFrameSide, limits::kMaxFrameSide, "px",
                   "frame height"),
            [](const JobScene& j) { return std::to_string(j.height); }),
      notInJob(key("output.formats", T::StringList, "[\"png\", \"exr\"]", "files written: png and/or exr (the EXR is linear, before exposure)"),
               "the files written, not what they hold"),
      // The panel's slider spans [-10, 10] EV: a finer step for the exposures in use.
      notInJob(ranged("output.exposure", T::Number, num(out.exposure), -30, 30, "EV", "display exposure, applied before the tone map", -10, 10),
               kDisplay),
      notInJob(key("output.tonemap", T::Choice, str(toneMapName(out.tonemap)), "clamp, reinhard or aces"), kDisplay),
      inJob(key("camera.position", T::Point, vec(cam.position), "eye, in metres"),
            [](const JobScene& j) { return jv(j.camera.position); }),
      inJob(key("camera.target", T::Point, vec(cam.target), "looked-at point (not the position)"),
            [](const JobScene& j) { return jv(j.camera.target); }),
      // The panel's slider spans [5, 120] degrees: past that the frame is mostly distortion or a dot.
      inJob(ranged("camera.fov_y", T::Number, num(cam.fovY), 1, 170, "degrees", "vertical field of view", 5, 120),
            [](const JobScene& j) { return jv(j.camera.fovY); }),
      inJob(key("scene.object", T::Choice, str(objectKindName(lab.object)), "sphere, plane or torus: the object shown"),
            [](const JobScene& j) { return std::string(objectKindName(j.object.kind)); }),
      inJob(key("scene.draw_lights", T::Bool, lab.drawLights ? "true" : "false",
                "every light with a shape (its kind has an intersect) drawn as emissive"),
            [](const JobScene& j) { return std::string(j.drawLights ? "true" : "false"); }),
      notInJob(key("scene.sphere", T::Table, "", "the sphere"), kTable),
      inJob(key("scene.sphere.center", T::Point, vec(defaultObject(O::Sphere).center), "centre, in metres"),
            ofObject(O::Sphere, [](const SceneObject& o) { return jv(o.center); })),
      inJob(ranged("scene.sphere.radius", T::Number, num(defaultObject(O::Sphere).radius), 1e-3, 1e3, "m", "radius"),
            ofObject(O::Sphere, [](const SceneObject& o) { return jv(o.radius); })),
      notInJob(key("scene.plane", T::Table, "", "the plane (a square facing +Y)"), kTable),
      inJob(key("scene.plane.center", T::Point, vec(defaultObject(O::Plane).center), "centre, in metres"),
            ofObject(O::Plane, [](const SceneObject& o) { return jv(o.center); })),
      inJob(ranged("scene.plane.half_extent", T::Number, num(defaultObject(O::Plane).radius), 1e-3, 1e3, "m", "half the side"),
            ofObject(O::Plane, [](const SceneObject& o) { return jv(o.radius); })),
      notInJob(key("scene.torus", T::Table, "", "the torus (about +Y)"), kTable),
      inJob(key("scene.torus.center", T::Point, vec(defaultObject(O::Torus).center), "centre, in metres"),
            ofObject(O::Torus, [](const SceneObject& o) { return jv(o.center); })),
      inJob(ranged("scene.torus.major_radius", T::Number, num(defaultObject(O::Torus).radius), 1e-3, 1e3, "m",
                   "centre to tube centre"),
            ofObject(O::Torus, [](const SceneObject& o) { return jv(o.radius); })),
      inJob(ranged("scene.torus.minor_radius", T::Number, num(defaultObject(O::Torus).minorRadius), 1e-3, 1e3, "m",
                   "tube radius"),
            ofObject(O::Torus, [](const SceneObject& o) { return jv(o.minorRadius); })),
      inJob(key("environment.file", T::Path, "", "required: an equirectangular .exr/.hdr, relative to the config's folder"),
            [](const JobScene& j) { return j.env.file; }),
      // The panel's slider spans one turn, [-180, 180] degrees.
      inJob(ranged("environment.rotation", T::Number, num(env.rotation), -360, 360, "degrees", "turn about environment.rotation_axis",
                   -180, 180),
            [](const JobScene& j) { return jv(j.env.rotationDeg); }),
      inJob(key("environment.rotation_axis", T::Vector, vec(env.rotationAxis), "any non-zero vector"),
            [](const JobScene& j) { return jv(j.env.rotationAxis); }),
      // The panel's slider spans [-10, 10] EV, as for output.exposure.
      inJob(ranged("environment.exposure", T::Number, num(env.exposure), -30, 30, "EV", "scales the radiance the techniques see", -10, 10),
            [](const JobScene& j) { return jv(j.env.exposureEV); }),
      inJob(ranged("environment.sh_order", T::Integer, std::to_string(env.shOrder), 0, sh::kMaxProjectOrder, "",
                   "0: the map as is; else its SH reconstruction of this order"),
            [](const JobScene& j) { return std::to_string(j.env.shOrder); }),
      inJob(key("environment.sh_window", T::Choice, str(sh::windowName(env.shWindow)), "none, hann or lanczos (the SH reconstruction's window)"),
            [](const JobScene& j) { return j.env.shWindow; }),
      notInJob(key("render.backend", T::Choice, str(lab.backend), "one of " + backendNames(Backends::Config)),
               "a reference is rendered on the CPU whatever the backend"),
      notInJob(key("technique.name", T::String, "", "required: a technique (`shadelab list`), or all"),
               "keyed by the job's technique, by name"),
      notInJob(key("params", T::Table, "", "params.<technique>.<parameter>: docs/techniques.md"),
               "keyed by the technique's parameter specs"),
      notInJob(key("lights", T::Table, "", "[[lights]], at most " + std::to_string(kMaxLights) + ": docs/scene.md; none: the default rig"),
               "keyed by each light kind's parameters (scene/light_kinds.h)"),
      notInJob(key("lesson.title", T::String, "\"\"", "a lesson's slide title (config/lessons)"), "words shown beside the frame"),
      notInJob(key("lesson.caption", T::String, "\"\"", "the caption the app shows with it"), "words shown beside the frame"),
  };
  return k;
}

}  // namespace

const char* configKeyTypeName(ConfigKeyType t) {
  switch (t) {
    case ConfigKeyType::Integer: return "integer";
    case ConfigKeyType::Number: return "number";
    case ConfigKeyType::Bool: return "bool";
    case ConfigKeyType::String: return "string";
    case ConfigKeyType::Choice: return "choice";
    case ConfigKeyType::Point: return "point";
    case ConfigKeyType::Vector: return "vector";
    case ConfigKeyType::Path: return "path";
    case ConfigKeyType::StringList: return "strings";
    case ConfigKeyType::Table: return "table";
  }
  return "?";
}

std::string ConfigKey::rangeText() const {
  if (!hasRange()) return "";
  std::ostringstream os;
  os << "[" << min << ", " << max << "]" << (unit.empty() ? "" : " " + unit);
  return os.str();
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = makeKeys();
  return keys;
}

const ConfigKey& configKey(const std::string& key) {
  for (const ConfigKey& k : configKeys())
    if (k.key == key) return k;
  throw Error("config key '" + key + "' has no row in src/config/config_keys.cpp");
}

std::set<std::string> configKeysUnder(const std::string& prefix) {
  std::set<std::string> names;
  const std::string p = prefix.empty() ? "" : prefix + ".";
  for (const ConfigKey& k : configKeys()) {
    if (k.key.compare(0, p.size(), p) != 0 || k.key.size() == p.size()) continue;
    const std::string rest = k.key.substr(p.size());
    names.insert(rest.substr(0, rest.find('.')));
  }
  return names;
}

}  // namespace shadelab
