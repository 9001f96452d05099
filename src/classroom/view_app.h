// The classroom app's window, renderer and loop (view.cpp) and its ImGui panel (panel.cpp).
#pragma once
#include <future>
#include <memory>
#include <optional>
#include <string>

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
  const Image& techniqueImage() const { return techniqueImage_; }
  bool techniqueImageCurrent() const { return techniqueImageVersion_ == state_.version; }
  const LabState& state() const { return state_; }
  gl::ShaderLoader& shaderLoader() { return renderer_->loader(); }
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
  void updateReference(bool wait);
  void updateDiff();
  void frame();
  void drawViews();
  void drawView(const Rect& r, unsigned texture, bool linear);
  Layout layout() const;  // framebuffer pixels
  float pixelScale() const;
  void screenshot(const std::string& path, const std::string& region);
  void watchShaders();

  ViewOptions options_;
  LabState state_;
  Status status_;
  std::unique_ptr<gl::WindowContext> window_;
  std::unique_ptr<GlRenderer> renderer_;
  std::unique_ptr<gl::Program> viewProgram_;
  std::unique_ptr<gl::FullscreenTriangle> triangle_;
  std::unique_ptr<gl::ImageTexture> referenceTexture_, errorTexture_;
  Image techniqueImage_;
  uint64_t techniqueImageVersion_ = 0, preparedVersion_ = 0, precomputedVersion_ = 0;
  Precomputed pre_;
  ProgressiveRender progressive_;  // the reference (or A|B's B), coarse to fine
  Progress refProgress_;
  uint64_t referenceStarted_ = 0;  // the state version the running reference is for
  Image referenceImage_;
  uint64_t referenceVersion_ = 0;
  FileWatch configWatch_, shaderWatch_;
  std::vector<double> renderTimes_, frameTimes_;
  size_t lastGood_ = 0;  // the last technique that rendered
  std::chrono::steady_clock::time_point frameStart_;
  int panelWidth_ = 420;
  std::string envPath_;  // the environment chooser's file field
  int screenshotCount_ = 0;
  size_t frameCount_ = 0;
  std::vector<std::pair<int, bool>> pendingKeys_;  // GLFW key, is a repeat
  uint64_t drawnVersion_ = 0;  // what the technique's target holds
  int rebuilds_ = 0;           // shader reloads so far
  std::pair<size_t, int> timedProgram_{size_t(-1), -1};  // technique and rebuild of the last draw
  bool busy_ = true;                                // the last frame changed something
  bool screenshotRequested_ = false;
  int selectedLight_ = 0;       // the light the panel, the arc keys and right drag move
  bool lightsEdited_ = false;   // edits not yet saved into the config
  std::string lightEditError_;  // why the last light edit was refused (checkLight)
};

}  // namespace shadelab::classroom
