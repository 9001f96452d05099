// Offscreen GL contexts behind one interface. The GL layer knows no technique maths.
//   osmesa : OSMesa, OpenGL 3.3 core
//   egl    : EGL, OpenGL ES 3.0   (surfaceless platform; EGL device platform where it is missing)
//   egl-gl : EGL, OpenGL 3.3 core (same platforms)
#pragma once
#include <memory>
#include <string>

namespace shadelab::gl {

enum class Api { Gl33Core, Gles30 };

class Context {
 public:
  virtual ~Context() = default;
  virtual Api api() const = 0;
  virtual void makeCurrent() = 0;
  // "osmesa: OpenGL 3.3 core (Mesa 22.3.6, llvmpipe ...)" - backend, platform, driver strings.
  const std::string& description() const { return description_; }
 protected:
  std::string description_;
};

// Creates, makes current and loads GL functions; throws Error saying which backend, API and
// version failed and what the driver said.
std::unique_ptr<Context> createContext(const std::string& backend);

}  // namespace shadelab::gl
