#include "classroom/state.h"
#include "scene/band_limit.h"

#include "render/job.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "technique/registry.h"
#include "core/paths.h"

namespace shadelab::classroom {
namespace fs = std::filesystem;

Orbit Orbit::from(const Camera& c) {
  Orbit o;
  o.target = c.target;
  o.start = c.position;
  const glm::vec3 d = c.position - c.target;
  o.distance = glm::length(d);
  o.pitch = std::asin(std::clamp(d.y / o.distance, -1.0f, 1.0f));
  o.yaw = std::atan2(d.x, d.z);
  return o;
}

glm::vec3 Orbit::position() const {
  if (!moved) return start;
  const float c = std::cos(pitch);
  return target + distance * glm::vec3(c * std::sin(yaw), std::sin(pitch), c * std::cos(yaw));
}

void Orbit::drag(float dx, float dy) {
  moved = true;
  yaw -= dx * 0.01f;
  // Short of the poles: there the camera's up is undefined.
  pitch = std::clamp(pitch + dy * 0.01f, -1.55f, 1.55f);
}

void Orbit::zoom(float steps) {
  moved = true;
  distance = std::clamp(distance * std::pow(0.9f, steps), 0.05f, 1e3f);
}

// A path watched already keeps the time last seen: an edit made after the last poll (while a
// config reload re-watches the shaders, say) is still reported.
void FileWatch::watch(const std::vector<std::string>& paths) {
  std::map<std::string, fs::file_time_type> times;
  for (const std::string& p : paths) {
    const auto known = times_.find(p);
    std::error_code ec;
    times[p] = known != times_.end() ? known->second : fs::last_write_time(p, ec);
  }
  times_.swap(times);
}

bool FileWatch::changed() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < interval_) return false;
  last_ = now;
  bool any = false;
  for (auto& [p, t] : times_) {
    std::error_code ec;
    const auto m = fs::last_write_time(p, ec);
    if (!ec && m != t) t = m, any = true;
  }
  return any;
}


void LabState::loadEnv(const std::string& file, float rotation, float exposureEV) {
  EnvironmentSettings s;
  s.file = file, s.rotation = rotation, s.exposure = exposureEV, s.shOrder = envShOrder, s.shWindow = envShWindow;
  s.rotationAxis = envRotationAxis;
  loadEnv(s);
}

void LabState::loadEnv(const EnvironmentSettings& s) {
  env = std::make_shared<const Environment>(loadEnvironment(s));
  envFile = s.file, envRotation = s.rotation, envExposure = s.exposure, envShOrder = s.shOrder, envShWindow = s.shWindow;
  envRotationAxis = s.rotationAxis;
  changed(true);
}

void LabState::apply(const LabConfig& c) {
  const EnvironmentSettings& e = c.environment;
  if (!env || e.file != envFile || e.rotation != envRotation || e.exposure != envExposure || e.shOrder != envShOrder ||
      e.shWindow != envShWindow || e.rotationAxis != envRotationAxis)
    loadEnv(e);
  config = c;
  if (c.technique != "all")
    for (size_t i = 0; i < techniques().size(); ++i)
      if (techniques()[i].name == c.technique) technique = i;
  params = c.params;
  paramsB = c.params;
  lights = c.lights;
  drawLights = c.drawLights;
  object = c.object;
  exposure = c.output.exposure;
  tonemap = c.output.tonemap;
  width = c.output.width, height = c.output.height;
  resetCamera();
  changed(true);  // technique and parameters may differ with the same environment: precompute again
}

void LabState::resetCamera() {
  orbit = Orbit::from(config.camera);
  fovY = config.camera.fovY;
  changed(false);
}

RenderJob LabState::job() const {
  // The config's job (render/job.h: its lights included), then what the panel changed.
  RenderJob j = jobFromConfig(config, current(), *env);
  j.params = params.at(current().name);
  j.camera.position = orbit.position();
  j.camera.target = orbit.target;
  j.camera.fovY = fovY;
  j.object = config.objects.at(object);
  j.width = width, j.height = height;
  j.lights = lights;
  j.drawLights = drawLights;
  return j;
}

RenderJob LabState::jobB() const {
  RenderJob j = job();
  j.technique = &currentB();
  j.params = paramsB.at(currentB().name);
  return j;
}

std::vector<std::string> shippedEnvironments() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator(fs::path(shadelab::dataDir()) / "media" / "world", ec))
    if (f.path().extension() == ".exr" || f.path().extension() == ".hdr") out.push_back(f.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace shadelab::classroom
