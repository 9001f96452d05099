#include "gl/context.h"

#include "core/backends.h"

#include <glad/gl.h>
#define EGL_EGL_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

#include <dlfcn.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"

namespace shadelab::gl {
namespace {

// OSMesa and EGL are opened when a context is first made, not linked: OSMesa maps LLVM
// (~0.16 s at load), and the commands that do not draw should not pay for it.
void* openLibrary(const char* backend, const char* soname, const char* package) {
  void* h = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = dlerror();
    throw Error(std::string(backend) + ": cannot load " + soname + " (" + (why ? why : "dlopen failed") +
                "); it comes with Debian's " + package);
  }
  return h;
}

template <typename F>
F symbol(void* lib, const char* backend, const char* soname, const char* name) {
  void* s = dlsym(lib, name);
  if (!s) throw Error(std::string(backend) + ": " + soname + " lacks " + name);
  return reinterpret_cast<F>(s);
}

struct OsMesaApi {
  decltype(&OSMesaCreateContextAttribs) createContextAttribs;
  decltype(&OSMesaMakeCurrent) makeCurrent;
  decltype(&OSMesaDestroyContext) destroyContext;
  decltype(&OSMesaGetProcAddress) getProcAddress;
};

const OsMesaApi& osmesa() {
  static const OsMesaApi api = [] {
    const char* so = "libOSMesa.so.8";
    void* h = openLibrary("osmesa", so, "libosmesa6");
#define SYM(field, name) symbol<decltype(OsMesaApi::field)>(h, "osmesa", so, #name)
    return OsMesaApi{SYM(createContextAttribs, OSMesaCreateContextAttribs), SYM(makeCurrent, OSMesaMakeCurrent),
                     SYM(destroyContext, OSMesaDestroyContext), SYM(getProcAddress, OSMesaGetProcAddress)};
#undef SYM
  }();
  return api;
}

struct EglApi {
  decltype(&eglQueryString) queryString;
  decltype(&eglGetProcAddress) getProcAddress;
  decltype(&eglGetError) getError;
  decltype(&eglInitialize) initialize;
  decltype(&eglBindAPI) bindApi;
  decltype(&eglChooseConfig) chooseConfig;
  decltype(&eglCreateContext) createContext;
  decltype(&eglCreatePbufferSurface) createPbufferSurface;
  decltype(&eglMakeCurrent) makeCurrent;
  decltype(&eglDestroySurface) destroySurface;
  decltype(&eglDestroyContext) destroyContext;
};

const EglApi& egl() {
  static const EglApi api = [] {
    const char* so = "libEGL.so.1";
    void* h = openLibrary("egl", so, "libegl1");
#define SYM(name) symbol<decltype(&name)>(h, "egl", so, #name)
    return EglApi{SYM(eglQueryString), SYM(eglGetProcAddress), SYM(eglGetError), SYM(eglInitialize),
                  SYM(eglBindAPI), SYM(eglChooseConfig), SYM(eglCreateContext), SYM(eglCreatePbufferSurface),
                  SYM(eglMakeCurrent), SYM(eglDestroySurface), SYM(eglDestroyContext)};
#undef SYM
  }();
  return api;
}

std::string glString(GLenum e) {
  const GLubyte* s = glGetString(e);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

bool hasGlExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const GLubyte* e = glGetStringi(GL_EXTENSIONS, GLuint(i));
    if (e && std::strcmp(reinterpret_cast<const char*>(e), name) == 0) return true;
  }
  return false;
}

// Loads GL entry points for the current context and checks what the lab relies on.
void loadAndCheck(const std::string& backend, Api api, GLADloadfunc load, std::string& description) {
  const char* want = api == Api::Gles30 ? "OpenGL ES 3.0" : "OpenGL 3.3 core";
  const int version = api == Api::Gles30 ? gladLoadGLES2(load) : gladLoadGL(load);
  if (version == 0) throw Error(backend + ": " + want + " context made, but loading its functions failed");
  const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
  const bool ok = api == Api::Gles30 ? major >= 3 : (major > 3 || (major == 3 && minor >= 3));
  if (!ok)
    throw Error(backend + ": asked for " + want + ", the driver gave " + glString(GL_VERSION));
  if (api == Api::Gles30) {
    // GLES 3.0 alone neither renders into nor filters 32-bit float textures.
    std::string missing;
    for (const char* ext : {"GL_EXT_color_buffer_float", "GL_OES_texture_float_linear"})
      if (!hasGlExtension(ext)) missing += std::string(missing.empty() ? "" : ", ") + ext;
    if (!missing.empty())
      throw Error(backend + ": " + want + " (" + glString(GL_RENDERER) + ") lacks " + missing +
                  ", needed for RGBA32F rendering and filtering");
  }
  // Cube maps filter across faces (GLES 3.0 always does; GL 3.3 only when asked).
  if (api == Api::Gl33Core) glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  description = backend + ": " + glString(GL_VERSION) + " on " + glString(GL_RENDERER);
}

// ---------------------------------------------------------------------------------- OSMesa
class OsMesaContext final : public Context {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = osmesa().createContextAttribs(attribs, nullptr);
    if (!ctx_)
      throw Error("osmesa: cannot create an OpenGL 3.3 core context (OSMesaCreateContextAttribs "
                  "returned NULL; Mesa prints its reason above when LIBGL_DEBUG=verbose is set)");
    makeCurrent();
    loadAndCheck("osmesa", Api::Gl33Core, reinterpret_cast<GLADloadfunc>(osmesa().getProcAddress), description_);
  }
  ~OsMesaContext() override { osmesa().destroyContext(ctx_); }
  Api api() const override { return Api::Gl33Core; }
  void makeCurrent() override {
    // The lab renders into its own framebuffer object; the window buffer is a 1x1 stand-in.
    if (!osmesa().makeCurrent(ctx_, pixel_, GL_UNSIGNED_BYTE, 1, 1))
      throw Error("osmesa: OSMesaMakeCurrent failed for the OpenGL 3.3 core context");
  }
 private:
  OSMesaContext ctx_ = nullptr;
  unsigned char pixel_[4] = {};
};

// ---------------------------------------------------------------------------------- EGL
std::string eglErrorName(EGLint e) {
  switch (e) {
#define CASE(x) case x: return #x;
    CASE(EGL_SUCCESS) CASE(EGL_NOT_INITIALIZED) CASE(EGL_BAD_ACCESS) CASE(EGL_BAD_ALLOC)
    CASE(EGL_BAD_ATTRIBUTE) CASE(EGL_BAD_CONFIG) CASE(EGL_BAD_CONTEXT) CASE(EGL_BAD_CURRENT_SURFACE)
    CASE(EGL_BAD_DISPLAY) CASE(EGL_BAD_MATCH) CASE(EGL_BAD_NATIVE_PIXMAP) CASE(EGL_BAD_NATIVE_WINDOW)
    CASE(EGL_BAD_PARAMETER) CASE(EGL_BAD_SURFACE) CASE(EGL_CONTEXT_LOST)
#undef CASE
  }
  return "EGL error " + std::to_string(e);
}

bool hasToken(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

class EglContext final : public Context {
 public:
  EglContext(const std::string& backend, Api api) : api_(api) {
    const char* want = api == Api::Gles30 ? "OpenGL ES 3.0" : "OpenGL 3.3 core";
    auto fail = [&](const std::string& what) {
      throw Error(backend + ": cannot create an " + std::string(want) + " context: " + what + " (" +
                  eglErrorName(egl().getError()) + ")");
    };
    const char* clientExt = egl().queryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl().getProcAddress("eglGetPlatformDisplayEXT"));
    if (!getPlatformDisplay) fail("EGL has no eglGetPlatformDisplayEXT");
    std::string platform;
    // Mesa: the surfaceless platform. A real GPU driver (NVIDIA) offers the device platform.
    if (hasToken(clientExt, "EGL_MESA_platform_surfaceless")) {
      dpy_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (dpy_ != EGL_NO_DISPLAY && !egl().initialize(dpy_, nullptr, nullptr)) dpy_ = EGL_NO_DISPLAY;
      platform = "surfaceless";
    }
    if (dpy_ == EGL_NO_DISPLAY && hasToken(clientExt, "EGL_EXT_platform_device")) {
      auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(egl().getProcAddress("eglQueryDevicesEXT"));
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (queryDevices && queryDevices(16, devices, &count))
        for (EGLint i = 0; i < count && dpy_ == EGL_NO_DISPLAY; ++i) {
          dpy_ = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (dpy_ != EGL_NO_DISPLAY && !egl().initialize(dpy_, nullptr, nullptr)) dpy_ = EGL_NO_DISPLAY;
          platform = "device " + std::to_string(i);
        }
    }
    if (dpy_ == EGL_NO_DISPLAY)
      fail(std::string("no EGL display on the surfaceless or device platform (client extensions: ") +
           (clientExt ? clientExt : "none") + ")");
    if (!egl().bindApi(api == Api::Gles30 ? EGL_OPENGL_ES_API : EGL_OPENGL_API)) fail("eglBindAPI refused the API");
    const EGLint cfgAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                 api == Api::Gles30 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg = nullptr;
    EGLint n = 0;
    if (!egl().chooseConfig(dpy_, cfgAttribs, &cfg, 1, &n) || n == 0) {
      const EGLint anyAttribs[] = {EGL_RENDERABLE_TYPE, api == Api::Gles30 ? EGL_OPENGL_ES3_BIT : EGL_OPENGL_BIT, EGL_NONE};
      if (!egl().chooseConfig(dpy_, anyAttribs, &cfg, 1, &n) || n == 0) fail("no matching EGLConfig");
    }
    std::vector<EGLint> ctxAttribs = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, api == Api::Gles30 ? 0 : 3};
    if (api == Api::Gl33Core)
      ctxAttribs.insert(ctxAttribs.end(), {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT});
    ctxAttribs.push_back(EGL_NONE);
    ctx_ = egl().createContext(dpy_, cfg, EGL_NO_CONTEXT, ctxAttribs.data());
    if (ctx_ == EGL_NO_CONTEXT) fail("eglCreateContext failed on the " + platform + " platform");
    // Surfaceless contexts need EGL_KHR_surfaceless_context; else a 1x1 pbuffer stands in.
    if (!hasToken(egl().queryString(dpy_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      const EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface_ = egl().createPbufferSurface(dpy_, cfg, pb);
      if (surface_ == EGL_NO_SURFACE) fail("no EGL_KHR_surfaceless_context and no pbuffer");
    }
    makeCurrent();
    loadAndCheck(backend + " (EGL " + platform + ")", api, reinterpret_cast<GLADloadfunc>(egl().getProcAddress), description_);
  }
  ~EglContext() override {
    egl().makeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) egl().destroySurface(dpy_, surface_);
    if (ctx_ != EGL_NO_CONTEXT) egl().destroyContext(dpy_, ctx_);
    // The display is left initialised: eglTerminate would end other contexts on it.
  }
  Api api() const override { return api_; }
  void makeCurrent() override {
    if (!egl().makeCurrent(dpy_, surface_, surface_, ctx_))
      throw Error("egl: eglMakeCurrent failed (" + eglErrorName(egl().getError()) + ")");
  }
 private:
  Api api_;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

std::unique_ptr<Context> createContext(const std::string& backend) {
  if (backend == "osmesa") return std::make_unique<OsMesaContext>();
  if (backend == "egl") return std::make_unique<EglContext>("egl", Api::Gles30);
  if (backend == "egl-gl") return std::make_unique<EglContext>("egl-gl", Api::Gl33Core);
  throw Error("unknown GL backend '" + backend + "' (known: " + backendNames(Backends::Gl) + ")");
}

}  // namespace shadelab::gl
