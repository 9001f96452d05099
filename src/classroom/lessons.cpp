#include "core/lesson_list.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "classroom/view_app.h"
#include "core/error.h"

namespace shadelab::classroom {
namespace fs = std::filesystem;

// The next or previous lesson after the config shown (the first when it is none of them): it
// becomes the watched config, loaded now; an error keeps the current one and is shown.
void ViewApp::stepLesson(int delta) {
  const std::vector<std::string> files = lessonFiles();
  if (files.empty()) return;
  const auto it = std::find(files.begin(), files.end(), fs::path(options_.config).lexically_normal().string());
  const long n = long(files.size());
  const long at = it == files.end() ? (delta > 0 ? 0 : n - 1) : ((it - files.begin()) + delta + n) % n;
  const std::string next = files[size_t(at)];
  try {
    state_.apply(loadConfig(next, options_.overrides, registryCatalog()));
    options_.config = next;
    watch_.config.watch({next});
    status_.configError.clear();
    watchShaders();
    std::printf("view: lesson %s\n", next.c_str());
    logEvent("lesson", {{"config", next}});
  } catch (const Error& e) {
    status_.configError = e.what();
    std::fprintf(stderr, "view: lesson error, keeping the current one: %s\n", e.what());
  }
  std::fflush(stdout), std::fflush(stderr);
}

// The lesson's title and caption, at the top of the panel, with its place in the list.
void ViewApp::panelLesson() {
  const LessonSettings& l = state_.config.lesson;
  if (l.title.empty() && l.caption.empty()) return;
  const std::vector<std::string> files = lessonFiles();
  const auto it = std::find(files.begin(), files.end(), fs::path(options_.config).lexically_normal().string());
  if (it != files.end())
    ImGui::Text("lesson %d/%d: %s", int(it - files.begin()) + 1, int(files.size()), l.title.c_str());
  else
    ImGui::Text("lesson: %s", l.title.c_str());
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.92f, 0.6f, 1.0f));
  ImGui::TextWrapped("%s", l.caption.c_str());
  ImGui::PopStyleColor();
  ImGui::TextDisabled("] / PageDown: next lesson, [ / PageUp: previous");
  ImGui::Separator();
}

}  // namespace shadelab::classroom
