// What the classroom app shows, apart from GL: the lab state (config, technique, parameters,
// orbit camera, environment), and the pollers behind hot reload.
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/config.h"
#include "render/frame.h"
#include "technique/registry.h"

namespace shadelab::classroom {

// Orbit about the config camera's target: yaw about +Y, pitch from the horizon, distance.
struct Orbit {
  glm::vec3 target{0.0f};
  float yaw = 0, pitch = 0, distance = 3;
  glm::vec3 start{0.0f};  // the config's position, used exactly until the first drag or zoom
  bool moved = false;
  static Orbit from(const Camera& c);
  glm::vec3 position() const;
  void drag(float dxPixels, float dyPixels);
  void zoom(float wheelSteps);
};

// Files watched by modification time, polled at most every `interval`.
class FileWatch {
 public:
  explicit FileWatch(std::chrono::milliseconds interval = std::chrono::milliseconds(150)) : interval_(interval) {}
  void watch(const std::vector<std::string>& paths);  // replaces the list; a new path's time is now
  bool changed();                                      // true once per edit
 private:
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point last_{};
  std::map<std::string, std::filesystem::file_time_type> times_;
};


// Everything a frame depends on. `version` changes whenever the image would; `preVersion`
// whenever the precompute step's inputs (technique, parameters, environment) do.
struct LabState {
  LabConfig config;                // the last config that loaded
  size_t technique = 0;            // index into techniques()
  std::map<std::string, ParamValues> params;
  ObjectKind object = ObjectKind::Sphere;
  Orbit orbit;
  float fovY = 45;
  std::shared_ptr<const Environment> env;
  std::string envFile;
  float envRotation = 0, envExposure = 0;
  glm::vec3 envRotationAxis{0, 1, 0};  // environment.rotation_axis: the panel turns about it
  std::vector<Light> lights;                 // the scene's lights (the config's, then the panel's edits)
  bool drawLights = false;                   // as emissive shapes in the picture
  int envShOrder = 0;                        // band limit (scene/band_limit.h): 0 none
  sh::Window envShWindow = sh::Window::None;
  float exposure = 0;
  ToneMap tonemap = ToneMap::Aces;
  int width = 640, height = 360;
  bool showReference = true, showError = true, showHelp = false;
  // A|B: the reference view shows technique B (its CPU twin) with its own parameters, and the
  // error view the difference of A (the technique) against B.
  bool abMode = false;
  size_t techniqueB = 0;
  std::map<std::string, ParamValues> paramsB;
  bool continuous = false;  // draw the technique every frame (for its timing), not only on changes
  uint64_t version = 1, preVersion = 1;

  const Technique& current() const { return techniques()[technique]; }
  void changed(bool affectsPrecompute) { ++version; if (affectsPrecompute) ++preVersion; }
  // Takes a config that loaded: technique, parameters, camera, object, environment, display.
  // Throws Error (the environment file) and then leaves the state as it was.
  void apply(const LabConfig& c);
  void loadEnv(const std::string& file, float rotation, float exposureEV);  // throws Error, keeps the old one
  void loadEnv(const EnvironmentSettings& s);  // the same with the band limit
  void resetCamera();
  RenderJob job() const;
  RenderJob jobB() const;  // the same scene with technique B and its parameters
  const Technique& currentB() const { return techniques()[techniqueB]; }
};

// The maps shipped in media/world (the environment chooser's list).
std::vector<std::string> shippedEnvironments();

}  // namespace shadelab::classroom
