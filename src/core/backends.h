// Every backend a frame is rendered on, in one table: the GL contexts (gl/context.cpp makes
// them), the CPU twin, and the technique's exact reference on the CPU (compare and render only,
// not a config's render.backend). Messages listing the known backends are made from it.
#pragma once
#include <string>

namespace shadelab {

struct BackendSpec {
  const char* name;
  bool gl;        // a GL context: osmesa (GL 3.3 core), egl (GLES 3.0), egl-gl (GL 3.3 core)
  bool inConfig;  // render.backend and --backend of render/compare/eval may name it
};
inline constexpr BackendSpec kBackends[] = {
    {"osmesa", true, true}, {"egl", true, true}, {"egl-gl", true, true}, {"cpu", false, true}, {"reference", false, false}};

inline const BackendSpec* findBackend(const std::string& name) {
  for (const BackendSpec& b : kBackends)
    if (name == b.name) return &b;
  return nullptr;
}
inline bool isGlBackend(const std::string& name) {
  const BackendSpec* b = findBackend(name);
  return b && b->gl;
}

enum class Backends { Gl, Config, All };
inline bool isIn(const BackendSpec& b, Backends which) {
  return which == Backends::All || (which == Backends::Gl ? b.gl : b.inConfig);
}
// "osmesa, egl, egl-gl, cpu" (Config): the names, for "known: ..." in messages.
inline std::string backendNames(Backends which, const char* sep = ", ") {
  std::string s;
  for (const BackendSpec& b : kBackends)
    if (isIn(b, which)) s += (s.empty() ? "" : sep) + std::string(b.name);
  return s;
}

}  // namespace shadelab
