#include "gl/window.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <vector>

#include "core/error.h"

namespace shadelab::gl {
namespace {

std::string glfwReason() {
#ifdef __EMSCRIPTEN__
  return "the browser gave no WebGL 2 context";  // emscripten's GLFW has no glfwGetError
#else
  const char* d = nullptr;
  const int code = glfwGetError(&d);
  return code == GLFW_NO_ERROR ? "no reason given" : (d ? d : "GLFW error " + std::to_string(code));
#endif
}

std::string glString(GLenum e) {
  const GLubyte* s = glGetString(e);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

}  // namespace

WindowContext::WindowContext(int width, int height, const std::string& title) {
  if (!glfwInit())
    throw Error("window: cannot start GLFW (" + glfwReason() +
                "); is there a display? Without one, run under xvfb-run");
#ifdef __EMSCRIPTEN__
  // The browser build (app/web): GLFW on a canvas with a WebGL 2 context, i.e. OpenGL ES 3.0,
  // whose functions emscripten links directly (no loader).
  api_ = Api::Gles30;
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) throw Error("window: cannot open a WebGL 2 canvas (" + glfwReason() + ")");
  makeCurrent();
#else
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_FALSE);  // the display shader encodes sRGB itself
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = glfwReason();
    glfwTerminate();
    throw Error("window: cannot open a " + std::to_string(width) + "x" + std::to_string(height) +
                " window with an OpenGL 3.3 core context (" + why + ")");
  }
  makeCurrent();
  glfwSwapInterval(1);
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress));
  if (version == 0 || GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw Error("window: asked for OpenGL 3.3 core, loading its functions failed");
  }
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);  // as the offscreen GL 3.3 contexts (gl/context.cpp)
#endif
  description_ = "window (GLFW " + std::string(glfwGetVersionString()).substr(0, 5) + "): " + glString(GL_VERSION) +
                 " on " + glString(GL_RENDERER);
}

WindowContext::~WindowContext() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void WindowContext::makeCurrent() { glfwMakeContextCurrent(window_); }
bool WindowContext::shouldClose() const { return glfwWindowShouldClose(window_); }
void WindowContext::swapBuffers() { glfwSwapBuffers(window_); }
void WindowContext::framebufferSize(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }

bool WindowContext::monitorSize(int& w, int& h) {
  w = 1600, h = 900;
  if (!glfwInit()) return false;
  if (GLFWmonitor* m = glfwGetPrimaryMonitor())
    if (const GLFWvidmode* mode = glfwGetVideoMode(m)) {
      w = mode->width, h = mode->height;
      return true;
    }
  return false;
}

ImageTexture::ImageTexture(const Image& img) {
  // GL's rows go bottom-up: upload the bottom row first so that v = 0 is the image's bottom.
  std::vector<float> rgb(size_t(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const glm::vec3 p = img.at(x, img.height - 1 - y);
      float* d = &rgb[(size_t(y) * img.width + x) * 3];
      d[0] = p.r, d[1] = p.g, d[2] = p.b;
    }
  glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, img.width, img.height, 0, GL_RGB, GL_FLOAT, rgb.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error("GL: uploading a " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                " RGB32F texture failed (GL error " + std::to_string(e) + ")");
}

ImageTexture::~ImageTexture() { glDeleteTextures(1, &id_); }

Image readWindowPixels(int x, int y, int w, int h, int framebufferHeight) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<unsigned char> rgb(size_t(w) * h * 3);
  glReadPixels(x, framebufferHeight - y - h, w, h, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  if (GLenum e = glGetError(); e != GL_NO_ERROR)
    throw Error("GL: reading back the window's pixels failed (GL error " + std::to_string(e) + ")");
  Image img(w, h);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const unsigned char* s = &rgb[(size_t(h - 1 - row) * w + col) * 3];
      img.at(col, row) = glm::vec3(s[0], s[1], s[2]) / 255.0f;
    }
  return img;
}

}  // namespace shadelab::gl
