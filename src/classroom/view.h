// `shadelab view`: the classroom app. A GLFW window (GL 3.3 core) showing one technique beside
// its reference and a false-colour error map, a Dear ImGui panel generated from the registry,
// and hot reload of the TOML config and the GLSL files.
#pragma once
#include <string>
#include <vector>

namespace shadelab::classroom {

struct ViewOptions {
  std::string config;                  // the TOML config, watched for edits
  std::vector<std::string> overrides;  // "key=value" as `render --set`, applied on every reload
  int frames = 0;                      // > 0: stop after this many frames (scripted runs)
  double seconds = 0;                  // > 0: stop after this many seconds (scripted runs)
  std::string screenshot;              // PNG written when a scripted run stops
  std::string region = "window";       // window | technique: what the screenshot holds
  std::string keys;                    // scripted key presses, one a frame from the first (n p r e c a d + - s h q)
  bool showHelp = false;                // start with the help overlay open
  std::string abTechnique;              // A|B from the start: technique B (A is the technique)
  int windowWidth = 0, windowHeight = 0;  // 0: fit the views and the panel to the screen
  std::string progressJson;             // each reference's first estimate and end, a JSON line each
};

// Runs the app until the window closes or a scripted run ends; returns the exit code. Throws
// Error when it cannot start (no display, unreadable config, no GL 3.3).
int runView(const ViewOptions& options);

}  // namespace shadelab::classroom
