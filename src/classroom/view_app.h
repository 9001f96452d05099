// The classroom app's window, renderer and loop (view.cpp) and its ImGui panel (panel.cpp).
#pragma once
#include <cstdio>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "classroom/progressive.h"
#include "classroom/state.h"
#include "classroom/view.h"
#include "core/diff.h"
#include "gl/shader.h"
#include "gl/window.h"
#include "render/gl_renderer.h"

namespace shadelab::classroom {

inline constexpr int kGap = 8, kLabel = 20;  // pixels between views; a view's label strip

struct Rect {
  int x = 0, y = 0, w = 0, h = 0;  // window pixels, origin top-left
};

// Where the views go: technique | reference | error, each under a label strip.
struct Layout {
  Rect technique, reference, error;
  float scale = 1;  // 1: the views show the render's pixels one to one
};

// What the panel shows besides the state: errors, figures, timings.
struct Status {
  std::string configError, shaderError, envError, referenceError;
  std::optional<DiffStats> diff;     // technique vs reference, for `diffVersion`
  // Where the technique is outside its domain over the same pixels (technique.h: DomainCase): a
  // line each, and whether the lab returns the limit there.
  std::vector<std::pair<std::string, bool>> outside;
  uint64_t diffVersion = 0;
  bool referenceExact = false;       // the technique's exact reference, else its CPU twin
  double referenceMs = 0;
  double renderMs = 0, frameMs = 0;  // medians of recent frames
  std::string device;
  std::string lastScreenshot;
};

class ViewApp {
 public:
  explicit ViewApp(const ViewOptions& o);
  ~ViewApp();
  int run();
  // One frame of run()'s loop without blocking: the browser build's timer calls it (app/web).
  void step();
  // What the browser build's test mode reads back: the technique's float image, and whether it
  // shows the current state.
  const Image& techniqueImage() const { return shown_.image; }
  bool techniqueImageCurrent() const { return shown_.imageVersion == state_.version; }
  const LabState& state() const { return state_; }
  gl::ShaderLoader& shaderLoader() { return gl_.renderer->loader(); }
  void selectTechnique(size_t index);
  void onKey(int key, int action);  // GLFW's key callback

  // panel.cpp
  void drawPanel();
  void drawHelp();
  void drawLabels();
  void panelTechnique();
  void panelParameters();
  void panelScene();
  void panelDisplay();
  void panelFigures();
  void panelLesson();  // lessons.cpp

  void stepLesson(int delta);  // lessons.cpp: the next (+1) or previous (-1) lesson
  void panelLights();          // panel_lights.cpp
  void panelAB();
  void moveSelectedLightOnArc(float deltaDeg);
  void dragSelectedLight(float dxPixels, float dyPixels);

 private:
  void reloadConfig();
  void reloadShaders();
  void handleInput();
  void keyAction(char key);
  void renderTechnique();
  void updateReference();
  bool stopReference(std::chrono::steady_clock::time_point since);
  void updateDiff();
  void frame();
  void drawViews();
  void drawView(const Rect& r, unsigned texture, bool linear);
  Layout layout() const;  // framebuffer pixels
  float pixelScale() const;
  void screenshot(const std::string& path, const std::string& region);
  void watchShaders();
  // One line of the --progress-json log, when open: {"event": EVENT, then FIELDS' keys in order}.
  // What tests and scripts read; the printed lines are for people.
  void logEvent(const char* event, const nlohmann::ordered_json& fields = nlohmann::ordered_json::object());
  void logLine(const nlohmann::ordered_json& line);  // any line: the reference's passes lead with "view"
  void reportStopped(const std::vector<ProgressiveRender::Stopped>& runs);

  // The inputs. state_.version changes whenever the picture would (it invalidates every
  // version below that copies it); state_.preVersion when the precompute's inputs change.
  ViewOptions options_;
  LabState state_;
  Status status_;  // what the panel shows; status_.diffVersion: the reference the figures are for

  // The window and the GL objects, made once (the technique's program: gl_.renderer).
  struct Gl {
    std::unique_ptr<gl::WindowContext> window;
    std::unique_ptr<GlRenderer> renderer;
    std::unique_ptr<gl::Program> viewProgram;
    std::unique_ptr<gl::FullscreenTriangle> triangle;
    std::unique_ptr<gl::ImageTexture> referenceTexture, errorTexture;  // of reference_.image, of the diff
  } gl_;

  // The technique's picture and what it is made of, each with the state version it holds: a
  // version behind state_'s means that step runs again (renderTechnique()).
  struct Shown {
    Precomputed pre;
    uint64_t precomputedVersion = 0;  // state_.preVersion of `pre`: the precompute runs again
    uint64_t preparedVersion = 0;     // state_.version uploaded (uniforms, textures): prepare again
    uint64_t drawnVersion = 0;        // state_.version the target holds: draw again
    Image image;                      // the target read back, for the diff and the browser's test
    uint64_t imageVersion = 0;        // state_.version of `image`: read again, then the diff
    size_t lastGood = 0;              // the last technique that rendered
    int rebuilds = 0;                 // shader reloads so far (a reload zeroes the versions above)
    std::pair<size_t, int> timedProgram{size_t(-1), -1};  // technique and rebuild of the last draw
  } shown_;

  // The reference (or A|B's B), rendered coarse to fine in the background.
  struct Reference {
    ProgressiveRender render;
    Progress progress;
    uint64_t startedVersion = 0;  // state_.version the running render is for: start another
    Image image;                  // the last pass that finished
    uint64_t version = 0;         // state_.version of `image`: the diff needs shown_.imageVersion equal
    std::FILE* log = nullptr;     // options_.progressJson, open for the run (every event, not only the reference's)
  } reference_;

  struct Watch {
    FileWatch config, shaders;  // the config file; the technique's shader files
  } watch_;

  struct Timing {
    std::vector<double> renderTimes, frameTimes;  // recent frames, for the medians in status_
    std::chrono::steady_clock::time_point frameStart;
    std::chrono::steady_clock::time_point end = std::chrono::steady_clock::time_point::max();  // a scripted run's --seconds
    size_t frameCount = 0;
    size_t timedDraws = 0;  // technique draws timed (renderTimes keeps the latest)
  } timing_;

  // The panel's and the keyboard's own state.
  struct Ui {
    int panelWidth = 420;
    std::string envPath;  // the environment chooser's file field
    int screenshotCount = 0;
    bool screenshotRequested = false;
    std::vector<std::pair<int, bool>> pendingKeys;  // GLFW key, is a repeat
    bool busy = true;                               // the last frame changed something
    int selectedLight = 0;       // the light the panel, the arc keys and right drag move
    bool lightsEdited = false;   // edits not yet saved into the config
    std::string lightEditError;  // why the last light edit was refused (checkLight)
  } ui_;
};

}  // namespace shadelab::classroom
