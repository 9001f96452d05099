#include "classroom/view.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#ifndef __EMSCRIPTEN__
#include <pthread.h>
#endif

#include "classroom/view_app.h"
#include "core/error.h"
#include "core/timing.h"
#include "gl/resources.h"
#include "render/job.h"

namespace shadelab::classroom {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kViewTextureUnit = 15;  // techniques bind units 0 (environment) and 1.. (precomputed)

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void pushTime(std::vector<double>& v, double ms) {
  v.push_back(ms);
  if (v.size() > 120) v.erase(v.begin());
}

// A first window that holds the panel and the three views one to one, if the screen allows.
void fitWindow(int w, int h, int panel, int& ww, int& wh) {
  int mw = 0, mh = 0;
  gl::WindowContext::monitorSize(mw, mh);
  const int oneRowW = panel + 3 * w + 4 * kGap, oneRowH = h + kLabel + 2 * kGap;
  if (oneRowW <= mw) ww = oneRowW, wh = std::max(oneRowH, 860);
  else ww = panel + 2 * w + 3 * kGap, wh = std::max(2 * (h + kLabel) + 3 * kGap, 860);
  ww = std::min(ww, mw), wh = std::min(wh, mh);
}

// SIGINT and SIGTERM end the app as closing its window does (a scripted run still writes its
// screenshot). A signal handler reaches only data with static storage: this is the one. The
// flag is a lock-free atomic (safe in a handler) that the reference's threads read too.
struct StopSignal {
  std::atomic<bool> requested;
  timespec at;  // CLOCK_MONOTONIC at the signal, written before `requested`
#ifndef __EMSCRIPTEN__
  pthread_t mainThread;  // set before the handler is installed
#endif
};
static_assert(std::atomic<bool>::is_always_lock_free);
StopSignal& stopSignal() {
  static StopSignal s;
  return s;
}
bool stopRequested() { return stopSignal().requested.load(); }
// When the signal came, on steady_clock (CLOCK_MONOTONIC on Linux).
Clock::time_point stopSignalTime() {
  const timespec t = stopSignal().at;
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(std::chrono::seconds(t.tv_sec) +
                                                                        std::chrono::nanoseconds(t.tv_nsec)));
}
extern "C" void onStopSignal(int sig) {
  StopSignal& s = stopSignal();
  if (!s.requested.load()) clock_gettime(CLOCK_MONOTONIC, &s.at);  // async-signal-safe
  s.requested.store(true);
#ifndef __EMSCRIPTEN__
  // Taken by another thread (a reference worker, one of llvmpipe's), the signal would leave the
  // main thread asleep in glfwWaitEventsTimeout for up to 0.2 s: sent on to it, it ends that
  // wait (EINTR). pthread_kill and pthread_self are async-signal-safe.
  if (!pthread_equal(pthread_self(), s.mainThread)) pthread_kill(s.mainThread, sig);
#else
  (void)sig;
#endif
}

// How long the end waits for a cancelled reference's threads: each stops before its next pixel
// (a slow reference's pixel: tens of ms); a thread still busy at the bound (inside a precompute)
// is not waited for.
constexpr double kStopBoundMs = 1000;

// The longest the UI sleeps while the reference renders with nothing else to do: the panel's live
// pixel count four times a second (each pass wakes it at once). Each frame redraws the window
// (llvmpipe, and the X server's copy): at full rate that took a third of the CPU from the reference.
constexpr double kLiveRefreshS = 0.25;

// A time in the log, to 0.1 ms.
double tenths(double ms) { return std::round(ms * 10) / 10; }

}  // namespace

// Paths may hold bytes that are not UTF-8: replaced (U+FFFD), the line stays JSON.
void ViewApp::logLine(const nlohmann::ordered_json& line) {
  if (!reference_.log) return;
  std::fprintf(reference_.log, "%s\n", line.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  std::fflush(reference_.log);
}

void ViewApp::logEvent(const char* event, const nlohmann::ordered_json& fields) {
  nlohmann::ordered_json line{{"event", event}};
  line.update(fields);
  logLine(line);
}

// One line for each cancelled reference run: how soon its threads stopped ("stopped" events:
// at_end for the run's own end, stopped false for a thread still busy).
void ViewApp::reportStopped(const std::vector<ProgressiveRender::Stopped>& runs) {
  for (const ProgressiveRender::Stopped& st : runs) {
    char pass[48] = "while setting up";
    if (st.pass > 0) std::snprintf(pass, sizeof pass, "in pass %d/%d", st.pass, st.passes);
    if (!st.stopped)
      std::printf("view: a reference thread cancelled %s is still busy %.0f ms after its cancel\n", pass, st.ms);
    else if (st.atEnd)
      std::printf("view: the reference stopped %s, %.0f ms after the end (%zu pixels finished after it)\n", pass, st.ms,
                  st.pixelsAfterCancel);
    else
      std::printf("view: a cancelled reference stopped %s, %.0f ms after its cancel (%zu pixels finished after it)\n", pass,
                  st.ms, st.pixelsAfterCancel);
    logEvent("stopped", {{"at_end", st.atEnd}, {"stopped", st.stopped}, {"pass", st.pass}, {"passes", st.passes},
                         {"ms", tenths(st.ms)}, {"pixels_after", st.pixelsAfterCancel}});
  }
  std::fflush(stdout);
}

ViewApp::ViewApp(const ViewOptions& o) : options_(o) {
  state_.apply(loadConfig(o.config, o.overrides, registryCatalog()));
  state_.showHelp = o.showHelp;
  if (!o.abTechnique.empty()) {
    const Technique& b = findTechnique(o.abTechnique);  // throws naming the known ones
    state_.abMode = true;
    state_.techniqueB = size_t(&b - techniques().data());
  }
  state_.continuous = o.frames > 0 || o.seconds > 0;  // scripted runs time every frame
  int ww = o.windowWidth, wh = o.windowHeight;
  if (ww <= 0 || wh <= 0) fitWindow(state_.width, state_.height, ui_.panelWidth, ww, wh);
  // X refuses a window's drawable past what it can hold, with a multi-line error of its own and
  // an exit: a window larger than the screen is refused here, in one line.
  int sw = 0, sh = 0;
  if (gl::WindowContext::monitorSize(sw, sh) && (ww > sw || wh > sh))
    throw Error("--window " + std::to_string(ww) + "x" + std::to_string(wh) + " is larger than the screen (" + std::to_string(sw) +
                "x" + std::to_string(sh) + ")");
  if (!o.progressJson.empty() && !(reference_.log = std::fopen(o.progressJson.c_str(), "w")))
    throw Error(o.progressJson + ": cannot write the progress log (--progress-json)");
  gl_.window = std::make_unique<gl::WindowContext>(ww, wh, "shadelab view");
  gl_.renderer = std::make_unique<GlRenderer>(*gl_.window);
  status_.device = gl_.window->description();
  const gl::ShaderLoader& loader = gl_.renderer->loader();
  gl_.viewProgram = std::make_unique<gl::Program>(loader.load("common/fullscreen_vs.glsl", gl_.window->api()),
                                               loader.load("common/view_fs.glsl", gl_.window->api()));
  gl_.triangle = std::make_unique<gl::FullscreenTriangle>();
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
  ImGui::StyleColorsDark();
  // Ours first: ImGui's GLFW backend chains to a key callback installed before it.
  glfwSetWindowUserPointer(gl_.window->window(), this);
  glfwSetKeyCallback(gl_.window->window(), [](GLFWwindow* w, int key, int, int action, int) {
    static_cast<ViewApp*>(glfwGetWindowUserPointer(w))->onKey(key, action);
  });
  ImGui_ImplGlfw_InitForOpenGL(gl_.window->window(), true);
  ImGui_ImplOpenGL3_Init(gl_.window->api() == gl::Api::Gles30 ? "#version 300 es" : "#version 330 core");
  watch_.config.watch({o.config});
  watchShaders();
  shown_.lastGood = state_.technique;
}

ViewApp::~ViewApp() {
  reference_.render.cancel();
  if (reference_.log) std::fclose(reference_.log);
  gl_.window->makeCurrent();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ViewApp::watchShaders() {
  try {
    const fs::path base = fs::path(gl_.renderer->loader().root()).parent_path();
    std::vector<std::string> paths;
    for (const std::string& f : gl_.renderer->sourceFiles(state_.current())) paths.push_back((base / f).string());
    watch_.shaders.watch(paths);
  } catch (const Error& e) {
    status_.shaderError = e.what();  // a missing include: shown, the last program stays
  }
}

void ViewApp::reloadConfig() {
  if (!watch_.config.changed()) return;
  try {
    state_.apply(loadConfig(options_.config, options_.overrides, registryCatalog()));
    status_.configError.clear();
    std::printf("view: config reloaded from %s\n", options_.config.c_str());
    logEvent("config reloaded", {{"config", options_.config}});
    watchShaders();
  } catch (const Error& e) {
    status_.configError = e.what();
    std::fprintf(stderr, "view: config error, keeping the last good config: %s\n", e.what());
  }
  std::fflush(stdout), std::fflush(stderr);
}

void ViewApp::reloadShaders() {
  if (!watch_.shaders.changed()) return;
  try {
    gl_.renderer->rebuild(state_.current());
    status_.shaderError.clear();
    ++shown_.rebuilds;
    shown_.preparedVersion = shown_.imageVersion = shown_.drawnVersion = 0;  // new program: uniforms again, new picture
    std::printf("view: shaders of %s recompiled\n", state_.current().name.c_str());
    logEvent("shaders recompiled", {{"technique", state_.current().name}});
  } catch (const Error& e) {
    status_.shaderError = e.what();
    std::fprintf(stderr, "view: shader error, keeping the last good program: %s\n", e.what());
  }
  watchShaders();
  std::fflush(stdout), std::fflush(stderr);
}

void ViewApp::selectTechnique(size_t index) {
  state_.technique = index % techniques().size();
  state_.changed(true);
  status_.shaderError.clear();  // another technique's; this one's, if any, shows when it compiles
  watchShaders();
  std::printf("view: technique %s\n", state_.current().name.c_str());
  logEvent("technique", {{"technique", state_.current().name}});
  std::fflush(stdout);
}

// One key's action; the keyboard and --keys (scripted runs) come through here.
void ViewApp::keyAction(char key) {
  const size_t n = techniques().size();
  switch (key) {
    case 'n': selectTechnique(state_.technique + 1); break;
    case 'p': selectTechnique(state_.technique + n - 1); break;
    case 'r': state_.showReference = !state_.showReference; break;
    case 'e': state_.showError = !state_.showError; break;
    case 'c': state_.resetCamera(); break;
    case 'a': state_.orbit.drag(-26.18f, 0), state_.changed(false); break;  // 15 degrees
    case 'd': state_.orbit.drag(26.18f, 0), state_.changed(false); break;
    case '+': state_.orbit.zoom(1), state_.changed(false); break;
    case '-': state_.orbit.zoom(-1), state_.changed(false); break;
    case 's': ui_.screenshotRequested = true; break;
    case 'h': state_.showHelp = !state_.showHelp; break;
    case 'q': glfwSetWindowShouldClose(gl_.window->window(), GLFW_TRUE); break;
    case ']': stepLesson(+1); break;
    case '.': moveSelectedLightOnArc(+5.0f); break;
    case ',': moveSelectedLightOnArc(-5.0f); break;
    case '[': stepLesson(-1); break;
    default: throw Error(std::string("--keys: no action for '") + key + "' (known: n p r e c a d + - s h q ] [ , .)");
  }
}

void ViewApp::onKey(int key, int action) {
  if (action != GLFW_RELEASE) ui_.pendingKeys.push_back({key, action == GLFW_REPEAT});
}

void ViewApp::handleInput() {
  const ImGuiIO& io = ImGui::GetIO();
  // Keys come from GLFW's callback (queued: a quick tap that starts and ends between two frames
  // still counts), unless ImGui has the keyboard (a text field is being edited).
  std::vector<std::pair<int, bool>> keys;
  keys.swap(ui_.pendingKeys);
  if (!io.WantCaptureKeyboard) {
    const std::map<int, char> actions = {{GLFW_KEY_N, 'n'}, {GLFW_KEY_RIGHT, 'n'}, {GLFW_KEY_P, 'p'}, {GLFW_KEY_LEFT, 'p'},
                                         {GLFW_KEY_R, 'r'}, {GLFW_KEY_E, 'e'},     {GLFW_KEY_C, 'c'}, {GLFW_KEY_A, 'a'},
                                         {GLFW_KEY_D, 'd'}, {GLFW_KEY_EQUAL, '+'}, {GLFW_KEY_KP_ADD, '+'},
                                         {GLFW_KEY_MINUS, '-'}, {GLFW_KEY_KP_SUBTRACT, '-'}, {GLFW_KEY_S, 's'},
                                         {GLFW_KEY_F12, 's'}, {GLFW_KEY_H, 'h'},   {GLFW_KEY_F1, 'h'}, {GLFW_KEY_Q, 'q'},
                                         {GLFW_KEY_ESCAPE, 'q'}, {GLFW_KEY_RIGHT_BRACKET, ']'},
                                         {GLFW_KEY_PAGE_DOWN, ']'}, {GLFW_KEY_LEFT_BRACKET, '['}, {GLFW_KEY_PAGE_UP, '['},
                                         {GLFW_KEY_PERIOD, '.'}, {GLFW_KEY_COMMA, ','}};
    for (const auto& [key, repeat] : keys) {
      const auto it = actions.find(key);
      if (it == actions.end()) continue;
      const bool repeats = std::string("npad+-.,").find(it->second) != std::string::npos;
      if (!repeat || repeats) keyAction(it->second);
    }
  }
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      state_.orbit.drag(io.MouseDelta.x, io.MouseDelta.y);
      state_.changed(false);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0))
      dragSelectedLight(io.MouseDelta.x, io.MouseDelta.y);
    if (io.MouseWheel != 0) {
      state_.orbit.zoom(io.MouseWheel);
      state_.changed(false);
    }
  }
}

// Renders the technique into its float target; on a failure (a technique whose shader does not
// compile) goes back to the last technique that rendered and shows why.
void ViewApp::renderTechnique() {
  for (int attempt = 0; attempt < 2; ++attempt) {
    const RenderJob job = state_.job();
    try {
      if (shown_.precomputedVersion != state_.preVersion) {
        shown_.pre = precomputeFor(job);
        shown_.precomputedVersion = state_.preVersion;
      }
      if (shown_.preparedVersion != state_.version) {
        gl_.renderer->prepare(job, shown_.pre);
        shown_.preparedVersion = state_.version;
      }
      // Drawn again only when something changed, unless timing every frame (scripted runs, or
      // the panel's checkbox) while no reference renders: an idle window leaves the CPU to
      // others, and a frame drawn beside the reference's threads would take a core from them
      // (and time the contention).
      if ((state_.continuous && !reference_.render.running()) || shown_.drawnVersion != state_.version) {
        const auto t0 = Clock::now();
        gl_.renderer->draw();
        // A program's first draw includes llvmpipe's shader compilation: not a frame time.
        const std::pair<size_t, int> program{state_.technique, shown_.rebuilds};
        if (program == shown_.timedProgram) pushTime(timing_.renderTimes, msSince(t0)), ++timing_.timedDraws;
        shown_.timedProgram = program;
        shown_.drawnVersion = state_.version;
        ui_.busy = true;
      }
      if (shown_.imageVersion != state_.version) {
        shown_.image = gl_.renderer->read();
        shown_.imageVersion = state_.version;
        updateDiff();
      }
      shown_.lastGood = state_.technique;
      return;
    } catch (const Error& e) {
      status_.shaderError = e.what();
      std::fprintf(stderr, "view: %s: %s\n", job.technique->name.c_str(), e.what());
      if (state_.technique == shown_.lastGood) throw;  // nothing left to fall back on
      state_.technique = shown_.lastGood;
      state_.changed(true);
      watchShaders();
    }
  }
}

void ViewApp::updateDiff() {
  if (shown_.image.empty() || reference_.image.empty() || shown_.imageVersion != reference_.version) return;
  // Over the object's pixels, with the display figures of what the view shows (core/diff.h).
  const PixelMask mask = surfaceMask(state_.job());
  status_.diff = diffImages(shown_.image, reference_.image, DiffOptions{&mask, DisplaySpec{state_.exposure, state_.tonemap}});
  const RenderJob job = state_.job();
  status_.outside.clear();
  for (const DomainCount& o : domainCounts(job, mask)) {
    char line[160];
    std::snprintf(line, sizeof line, "  outside its domain: %s (%s), %zu px, light %d (%s)", o.domainCase->id,
                  o.domainCase->limit ? "limit" : "method", o.pixels, o.light, lightKindName(job.lights[size_t(o.light)].kind));
    status_.outside.emplace_back(line, o.domainCase->limit);
  }
  status_.diffVersion = reference_.version;
  gl_.errorTexture = std::make_unique<gl::ImageTexture>(errorHeatmap(shown_.image, reference_.image, -5.0f, 0.0f, &mask));
}

// The reference (the technique's exact one, else its CPU twin) renders in the background; the
// views show its latest pass.
void ViewApp::updateReference() {
  // A new state starts its run at once; the one before is cancelled, not waited for.
  if (reference_.startedVersion != state_.version && (state_.showReference || state_.showError)) {
    const bool ab = state_.abMode;
    status_.referenceExact = !ab && state_.current().reference != nullptr;
    reference_.render.start(ab ? state_.jobB() : state_.job(), ab ? Precomputed{} : shown_.pre, state_.env, status_.referenceExact,
                       state_.version, ab);
    reference_.startedVersion = state_.version;
    status_.referenceError.clear();
  }
  reportStopped(reference_.render.reapStopped());
  Image preview;
  Progress p;
  if (reference_.render.take(preview, p)) {
    const bool first = reference_.version != p.version;  // this state's first estimate (a slow frame may skip pass 1)
    reference_.image = std::move(preview);
    reference_.version = p.version;
    reference_.progress = p;
    status_.referenceMs = p.ms;
    if (first || p.done) {
      const char* name = (state_.abMode ? state_.currentB() : state_.current()).name.c_str();
      std::printf("view: %s pass %d/%d of %s after %.0f ms (%zu of %zu pixels)\n", state_.abMode ? "B" : "reference", p.pass,
                  p.passes, name, p.ms, p.pixelsDone, p.pixels),
          std::fflush(stdout);
      logLine({{"view", state_.abMode ? "B" : "reference"}, {"technique", name}, {"exact", status_.referenceExact},
               {"event", p.done ? "converged" : "first"}, {"pass", p.pass}, {"passes", p.passes}, {"ms", tenths(p.ms)},
               {"pixels_done", p.pixelsDone}, {"pixels", p.pixels}});
    }
    gl_.referenceTexture = std::make_unique<gl::ImageTexture>(reference_.image);
    updateDiff();
  }
  if (status_.referenceError.empty() && !reference_.render.error().empty()) {
    status_.referenceError = reference_.render.error();
    status_.shaderError = std::string("reference: ") + status_.referenceError;
  }
}

// Framebuffer pixels per window unit (ImGui's unit): 1 on X11, 2 on a HiDPI display that scales.
float ViewApp::pixelScale() const {
  int fbw = 0, fbh = 0, ww = 0, wh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  glfwGetWindowSize(gl_.window->window(), &ww, &wh);
  return ww > 0 && fbw > 0 ? float(fbw) / float(ww) : 1.0f;
}

Layout ViewApp::layout() const {
  int fbw = 0, fbh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  const int n = 1 + state_.showReference + state_.showError;
  const int x0 = int(std::lround(ui_.panelWidth * pixelScale())) + kGap, availW = fbw - x0 - kGap, availH = fbh - kGap;
  const float w = float(state_.width), h = float(state_.height);
  Layout best;
  int bestCols = 1;
  best.scale = -1;
  for (int cols = n; cols >= 1; --cols) {
    const int rows = (n + cols - 1) / cols;
    const float s = std::min({1.0f, (availW - (cols - 1) * kGap) / (cols * w),
                              (availH - rows * (kLabel + kGap)) / (rows * h)});
    if (s > best.scale + 1e-6f) best.scale = s, bestCols = cols;
  }
  best.scale = std::max(best.scale, 0.05f);
  const int sw = std::max(1, int(std::lround(w * best.scale))), sh = std::max(1, int(std::lround(h * best.scale)));
  auto place = [&](int i) {
    const int col = i % bestCols, row = i / bestCols;
    return Rect{x0 + col * (sw + kGap), kGap + row * (kLabel + sh + kGap) + kLabel, sw, sh};
  };
  int i = 0;
  best.technique = place(i++);
  if (state_.showReference) best.reference = place(i++);
  if (state_.showError) best.error = place(i++);
  return best;
}

void ViewApp::drawView(const Rect& r, unsigned texture, bool linear) {
  int fbw = 0, fbh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  const int y = fbh - r.y - r.h;  // GL's origin is the bottom-left
  glViewport(r.x, y, r.w, r.h);
  gl::useProgram(gl_.viewProgram->id());
  glActiveTexture(GL_TEXTURE0 + kViewTextureUnit);
  glBindTexture(GL_TEXTURE_2D, texture);
  gl::setUniform(gl_.viewProgram->uniform("u_image"), kViewTextureUnit);
  gl::setUniform(gl_.viewProgram->uniform("u_viewOrigin"), glm::vec2(r.x, y));
  gl::setUniform(gl_.viewProgram->uniform("u_viewSize"), glm::vec2(r.w, r.h));
  gl::setUniform(gl_.viewProgram->uniform("u_linear"), linear ? 1 : 0);
  gl::setUniform(gl_.viewProgram->uniform("u_exposure"), state_.exposure);
  gl::setUniform(gl_.viewProgram->uniform("u_toneMap"), int(state_.tonemap));
  gl_.triangle->draw();
  glActiveTexture(GL_TEXTURE0);
}

void ViewApp::drawViews() {
  int fbw = 0, fbh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fbw, fbh);
  glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const Layout l = layout();
  drawView(l.technique, gl_.renderer->targetTexture(), true);
  if (state_.showReference && gl_.referenceTexture) drawView(l.reference, gl_.referenceTexture->id(), true);
  if (state_.showError && gl_.errorTexture) drawView(l.error, gl_.errorTexture->id(), false);
}

void ViewApp::screenshot(const std::string& path, const std::string& region) {
  int fbw = 0, fbh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  Rect r{0, 0, fbw, fbh};
  if (region == "technique") {
    const Layout l = layout();
    if (l.scale < 1.0f)
      throw Error("--region technique: the window shows the technique at " + std::to_string(l.scale) +
                  " of its size; give a larger --window or a smaller --size");
    r = l.technique;
  }
  writePngDisplay(gl::readWindowPixels(r.x, r.y, r.w, r.h, fbh), path);
  status_.lastScreenshot = path;
  std::printf("view: wrote %s (%s, %dx%d)\n", path.c_str(), region.c_str(), r.w, r.h);
  logEvent("screenshot", {{"file", path}, {"region", region}});
  std::fflush(stdout);
}

void ViewApp::frame() {
  // Idle (nothing changed last frame): sleep until an event or 0.2 s, which still polls the
  // watched files 5 times a second. While the reference renders (timing every frame or not):
  // until an event, its next pass (which wakes the UI: wakeOn) or kLiveRefreshS, the panel's
  // live count, so that its threads keep the cores; never past a scripted run's end.
  const bool rendering = reference_.render.running();
  const bool idle = !ui_.busy && (!state_.continuous || rendering);
#ifdef __EMSCRIPTEN__
  (void)idle;  // the browser's timer paces the frames (app/web/web_main.cpp)
#else
  if (idle && rendering)
    glfwWaitEventsTimeout(std::clamp(std::chrono::duration<double>(timing_.end - Clock::now()).count(), 0.0, kLiveRefreshS));
  else if (idle) glfwWaitEventsTimeout(0.2);
  else glfwPollEvents();
#endif
  ui_.busy = false;
  const auto t0 = Clock::now();
  reloadConfig();
  reloadShaders();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  // A clock that stands still (headless Chromium's virtual time) gives ImGui no time step.
  if (ImGui::GetIO().DeltaTime <= 0) ImGui::GetIO().DeltaTime = 1.0f / 60.0f;
  ImGui::NewFrame();
  handleInput();
  if (timing_.frameCount < options_.keys.size()) keyAction(options_.keys[timing_.frameCount]);  // one scripted key a frame
  ++timing_.frameCount;
  drawPanel();
  drawHelp();
  // A reference of a state gone by is stopped now, not after this frame's precompute (seconds
  // for some techniques); updateReference() starts the new state's.
  if (reference_.startedVersion != state_.version) reference_.render.cancel();
  renderTechnique();
  updateReference();
  drawViews();
  drawLabels();
  ImGui::Render();
  int fbw = 0, fbh = 0;
  gl_.window->framebufferSize(fbw, fbh);
  glViewport(0, 0, fbw, fbh);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (ui_.screenshotRequested) {
    ui_.screenshotRequested = false;
    try {
      screenshot("shadelab-view-" + std::to_string(++ui_.screenshotCount) + ".png", "window");
    } catch (const Error& e) {
      status_.envError = e.what();
    }
  }
  timing_.frameStart = t0;
}

void ViewApp::step() {
  frame();
  gl_.window->swapBuffers();
  pushTime(timing_.frameTimes, msSince(timing_.frameStart));
  status_.renderMs = median(timing_.renderTimes);
  status_.frameMs = median(timing_.frameTimes);
}

// Cancels the reference and waits for its threads, at most kStopBoundMs; false when one is still
// busy. since: when the end was asked for (the signal, the deadline).
bool ViewApp::stopReference(Clock::time_point since) {
  const std::vector<ProgressiveRender::Stopped> runs = reference_.render.stopAll(kStopBoundMs, since);
  reportStopped(runs);
  return std::all_of(runs.begin(), runs.end(), [](const ProgressiveRender::Stopped& st) { return st.stopped; });
}

int ViewApp::run() {
  const bool scripted = options_.frames > 0 || options_.seconds > 0;
  const auto start = Clock::now();
  int frames = 0;
#ifndef __EMSCRIPTEN__
  stopSignal().mainThread = pthread_self();
#endif
  reference_.render.abortOn(&stopSignal().requested);
  const Clock::time_point deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.seconds));
  if (options_.seconds > 0) reference_.render.abortAt(deadline), timing_.end = deadline;  // its threads stop on time, not a frame later
#ifndef __EMSCRIPTEN__
  reference_.render.wakeOn([] { glfwPostEmptyEvent(); });  // thread-safe in GLFW
#endif
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  while (!gl_.window->shouldClose()) {
    frame();
    if (++frames == 1) {
      const double ms = msSince(start);
      std::printf("view: running (first frame after %.0f ms)\n", ms), std::fflush(stdout);
      logEvent("running", {{"ms", tenths(ms)}});
    }
    const bool signalled = stopRequested();
    const bool late = options_.seconds > 0 && msSince(start) >= 1000 * options_.seconds;
    const bool done = signalled || (scripted && ((options_.frames > 0 && frames >= options_.frames) || late));
    if (done) {
      // The end does not wait for a reference that may take minutes: its threads are stopped,
      // leaving the CPU to the screenshot of the frame just drawn (the reference's pass it
      // shows is in its label).
      stopReference(signalled ? stopSignalTime() : late ? deadline : Clock::now());
      if (!options_.screenshot.empty()) screenshot(options_.screenshot, options_.region);
    }
    gl_.window->swapBuffers();
    pushTime(timing_.frameTimes, msSince(timing_.frameStart));
    status_.renderMs = median(timing_.renderTimes);
    status_.frameMs = median(timing_.frameTimes);
    if (done) break;
  }
  std::printf("view: %d frames of %s at %dx%d; technique render median %.2f ms (glFinish, %zu draws timed, none while a "
              "reference renders), frame median %.2f ms; %s\n",
              frames, state_.current().name.c_str(), state_.width, state_.height, median(timing_.renderTimes),
              timing_.timedDraws, median(timing_.frameTimes), status_.device.c_str());
  // A scripted run that ends with an error on screen says so in its exit code.
  const int rc = scripted && !(status_.configError.empty() && status_.shaderError.empty()) ? 1 : 0;
  if (!stopReference(Clock::now())) {
    // Static data (the registry's tables) would be destroyed under the thread still reading it:
    // the process ends here, its output flushed, without running destructors.
    std::fprintf(stderr, "view: a reference thread is still busy %.0f ms after the end: exiting without it\n", kStopBoundMs);
    std::fflush(stderr);
    std::_Exit(rc);
  }
  return rc;
}

int runView(const ViewOptions& options) {
  if (options.region != "window" && options.region != "technique")
    throw Error("--region " + options.region + ": expected window or technique");
  ViewApp app(options);
  return app.run();
}

}  // namespace shadelab::classroom
