// A window's GL 3.3 core context (GLFW; in the browser build a WebGL 2 = GLES 3.0 canvas), so that GlRenderer renders inside the classroom app,
// and the GL pieces the app shows with: float images as textures, the window's pixels read back.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "gl/context.h"

struct GLFWwindow;

namespace shadelab::gl {

class WindowContext final : public Context {
 public:
  // Opens a window with an OpenGL 3.3 core context and loads GL functions (glad); throws Error
  // with GLFW's reason (no display, no GL 3.3) otherwise.
  WindowContext(int width, int height, const std::string& title);
  ~WindowContext() override;
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;
  Api api() const override { return api_; }
  void makeCurrent() override;
  GLFWwindow* window() const { return window_; }
  bool shouldClose() const;
  void swapBuffers();
  void framebufferSize(int& w, int& h) const;
  // The largest window the primary monitor shows (for the first layout).
  static bool monitorSize(int& w, int& h);  // false (and 1600x900): no display to ask
 private:
  GLFWwindow* window_ = nullptr;
  Api api_ = Api::Gl33Core;
};

// An RGB float image as a GL texture (nearest filtering, the image's top row at the top).
class ImageTexture {
 public:
  explicit ImageTexture(const Image& img);
  ~ImageTexture();
  ImageTexture(const ImageTexture&) = delete;
  ImageTexture& operator=(const ImageTexture&) = delete;
  unsigned id() const { return id_; }
 private:
  unsigned id_ = 0;
};

// Reads w x h pixels of the default framebuffer's back buffer at window pixel (x, y) from the
// top-left, as display-space RGB in [0, 1], row 0 at the top.
Image readWindowPixels(int x, int y, int w, int h, int framebufferHeight);

}  // namespace shadelab::gl
