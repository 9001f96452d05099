// The config's own keys (output, camera, scene, environment, render, technique, lesson), one row
// each, as a technique declares its parameters: loadConfig checks by these rows, the app's panel
// takes its slider ranges from them, the reference cache keys a frame by them, and
// docs/config-keys.md is printed from them (`shadelab list --config-keys --markdown`), so the
// four cannot disagree.
#pragma once
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "scene/environment.h"
#include "scene/scene.h"

namespace shadelab {

// What a render job holds of the config's own keys (render/job.h: jobScene builds it from a
// RenderJob): what a row's jobValue reads.
struct JobScene {
  const Camera& camera;
  const SceneObject& object;
  const Environment& env;
  int width, height;
  bool drawLights;
};

enum class ConfigKeyType { Integer, Number, Bool, String, Choice, Point, Vector, Path, StringList, Table };
const char* configKeyTypeName(ConfigKeyType t);

struct ConfigKey {
  std::string key;  // "camera.fov_y"
  ConfigKeyType type;
  std::string def;  // the default as written in TOML; "" when the key is required or has none
  double min = 0, max = 0;  // inclusive; Integer and Number only
  std::string unit;
  std::string summary;  // one line
  // A slider's comfortable span inside [min, max] (the panel's); both 0: the whole range. The
  // config still takes any value in [min, max].
  double uiMin = 0, uiMax = 0;
  // Its value as a render job holds it, as text: what the reference cache keys a frame by
  // (report/reference_cache.cpp; a Path by its file's size and time); "" where the job has none
  // (scene.plane.center under a sphere). Null: no frame's radiance reads the key, for the reason
  // in notInJob (display only, or keyed by specs of its own).
  std::function<std::string(const JobScene&)> jobValue;
  std::string notInJob;
  bool hasRange() const { return type == ConfigKeyType::Integer || type == ConfigKeyType::Number; }
  bool hasUiRange() const { return uiMin != 0 || uiMax != 0; }
  double sliderMin() const { return hasUiRange() ? uiMin : min; }
  double sliderMax() const { return hasUiRange() ? uiMax : max; }
  std::string rangeText() const;  // "[1, 170] degrees"; "" without a range
};

const std::vector<ConfigKey>& configKeys();
// The row of `key` ("camera.fov_y"); throws Error for a key that has none (a bug, not input).
const ConfigKey& configKey(const std::string& key);
// The names directly under `prefix` ("camera" -> position, target, fov_y; "" -> the sections).
std::set<std::string> configKeysUnder(const std::string& prefix);

}  // namespace shadelab
