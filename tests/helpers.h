// Small helpers shared by the tests.
#pragma once
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/image.h"
#include "core/paths.h"
#include "mapping/equirect.h"
#include "scene/lights.h"

namespace shadelab::test {

// A fresh folder of this process: CTest runs test cases as separate processes side by side
// (-j2), and two of them clearing one shared folder failed each other.
inline std::string tmpDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(SHADELAB_TEST_TMP) / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string mediaPath(const std::string& rel) { return shadelab::dataDir() + "/media/" + rel; }

// The message of the Error that f throws ("" when it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A lat-long (equirect) image, 2h x h, of f(world direction) at its texel centres.
template <class F>
Image latlong(int h, F&& f) {
  Image img(2 * h, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < 2 * h; ++i) img.at(i, j) = f(mapping::equirectUvToDir({(i + 0.5f) / (2 * h), (j + 0.5f) / h}));
  return img;
}

// A rect light's half edges: its own state, set by name through its parameters.
inline void setHalfEdges(Light& L, glm::vec3 u, glm::vec3 v) {
  lightParam(LightKind::Rect, "half_u").setVec(L, u);
  lightParam(LightKind::Rect, "half_v").setVec(L, v);
}
inline glm::vec3 halfEdge(const Light& L, const char* name) { return lightParam(LightKind::Rect, name).vec(L); }

// L(d) = d + 2 (all positive): a linear radiance, whose lobe-weighted means have closed forms.
inline Image directionImage(int h) {
  return latlong(h, [](glm::vec3 d) { return d + glm::vec3(2.0f); });
}

}  // namespace shadelab::test
