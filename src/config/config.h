// The lab's TOML configuration (toml++). Every key is checked: unknown keys, wrong types and
// out-of-range values are errors naming file:line:column and the key, before anything renders.
// Command-line flags become overrides of the same keys, checked the same way.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/params.h"
#include "scene/band_limit.h"
#include "scene/lights.h"
#include "scene/scene.h"

namespace shadelab {

struct OutputSettings {
  int width = 640, height = 360;
  std::vector<std::string> formats{"png", "exr"};
  float exposure = 0.0f;  // EV, display only
  ToneMap tonemap = ToneMap::Aces;
};

// A lesson (config/lessons/*.toml): a slide's title and the caption the app shows with it.
struct LessonSettings {
  std::string title, caption;
};

struct LabConfig {
  std::string path;
  OutputSettings output;
  Camera camera;
  ObjectKind object = ObjectKind::Sphere;
  std::map<ObjectKind, SceneObject> objects;  // all three, so that --object switches
  EnvironmentSettings environment;
  std::string technique;
  std::string backend = "osmesa";
  std::map<std::string, ParamValues> params;  // every technique: defaults, then the config's
  // [[lights]] (at most kMaxLights); defaultLightRig() when the config has no `lights` key.
  std::vector<Light> lights = defaultLightRig();
  LessonSettings lesson;  // [lesson]; empty outside config/lessons
  bool drawLights = false;  // scene.draw_lights: every light with a shape (its kind has an intersect) drawn as emissive

  const SceneObject& sceneObject() const { return objects.at(object); }
};

// The technique parameter specs by name, or null for an unknown technique; and the names.
struct TechniqueCatalog {
  std::function<const std::vector<ParamSpec>*(const std::string&)> specs;
  // The given values nothing reads at the others (Technique::unreadGiven); null: all are read.
  std::function<UnreadParams(const std::string&, const ParamValues&)> unread;
  std::vector<std::string> names;
};

// The object of kind k before the config's scene.<kind> table (its keys' defaults).
SceneObject defaultObject(ObjectKind k);

// overrides: "key.path=value" in TOML syntax (value as in the file), applied over the file.
// Throws Error "file:line:col: key: what is wrong".
LabConfig loadConfig(const std::string& path, const std::vector<std::string>& overrides,
                     const TechniqueCatalog& catalog);

// The flags every scene command has (render, compare, eval, view), empty when not given, as
// overrides of their keys: technique.name, environment.file, render.backend, scene.object, and
// output.width / output.height from --size WxH. Values are quoted as TOML strings and checked
// (length, no ' or control character); throws Error naming the flag or the value.
struct SceneFlagValues {
  std::string technique, env, backend, object, size;
};
std::vector<std::string> flagOverrides(const SceneFlagValues& f);
// "WxH" (or "WXH"): throws Error "<flag> <s>: expected WxH, e.g. 1280x720"; positive: both > 0.
void parseSizeFlag(const std::string& s, const std::string& flag, int& w, int& h, bool positive = false);

}  // namespace shadelab
