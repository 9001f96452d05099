#include "cli/view_command.h"
#include "cli/validators.h"

#include <CLI/CLI.hpp>

#include <memory>

#include "classroom/view.h"
#include "config/config.h"
#include "core/error.h"
#include "core/lesson_list.h"
#include "core/plugin.h"
#include "core/paths.h"

namespace shadelab::cli {
namespace {

struct ViewFlags {
  classroom::ViewOptions o;
  std::string technique, env, object, size, window, lesson, a, b;
};

int runView(ViewFlags f) {
  if (!f.lesson.empty()) f.o.config = lessonPath(f.lesson);
  if (!f.a.empty()) f.technique = f.a;
  if (!f.b.empty()) f.o.abTechnique = f.b;
  // Flags become config overrides, applied again on every reload of the file.
  int w = 0, h = 0;
  if (!f.size.empty()) parseSizeFlag(f.size, "--size", w, h, /*positive=*/true);
  const std::vector<std::string> o = flagOverrides({f.technique, f.env, "", f.object, f.size});
  if (!f.window.empty()) parseSizeFlag(f.window, "--window", f.o.windowWidth, f.o.windowHeight, /*positive=*/true);
  f.o.overrides.insert(f.o.overrides.begin(), o.begin(), o.end());
  if (!f.o.screenshot.empty() && f.o.frames <= 0 && f.o.seconds <= 0)
    throw Error("--screenshot is written when a scripted run ends: give --frames N or --seconds S");
  // The app and its libraries (GLFW, X11, ImGui) live in a plug-in that only this command opens.
  const char* so = "shadelab-view.so";
  using Entry = int (*)(const classroom::ViewOptions*, char*, size_t);
  const auto entry = reinterpret_cast<Entry>(pluginSymbol(openPlugin(so), so, "shadelab_view_main"));
  char err[4096] = "";
  const int rc = entry(&f.o, err, sizeof err);
  if (rc < 0) throw Error(err);
  return rc;
}

}  // namespace

void addViewCommand(CLI::App& parent, Subcommands& out) {
  auto f = std::make_shared<ViewFlags>();
  f->o.config = shadelab::dataDir() + "/config/default.toml";
  CLI::App* v = parent.add_subcommand("view", "the classroom app: a window with the technique, its reference and "
                                              "the error map, a panel, and hot reload of the config and GLSL");
  v->add_option("--config,-c", f->o.config, "TOML config, reloaded when saved (default: config/default.toml)");
  v->add_option("--lesson,-l", f->lesson, "start with a lesson of config/lessons (its name, e.g. 16-sh-basis, or its "
                                         "number); ] and [ step through them")->excludes(v->get_option("--config"));
  v->add_option("--a", f->a, "A|B mode: technique A (as --technique)");
  v->add_option("--b", f->b, "A|B mode: technique B, shown beside A (its CPU twin) with the difference map "
                              "(the same as A: two parameter sets, B's edited in the panel)");
  v->add_option("--technique,-t", f->technique, "technique to start with (see `shadelab list`)");
  v->add_option("--env,-e", f->env, "environment map, overrides environment.file");
  v->add_option("--object", f->object, "sphere | plane | torus");
  v->add_option("--size,-s", f->size, "render size WxH (output.width/height), shown one to one when it fits");
  v->add_option("--set", f->o.overrides, "override any config key: --set camera.fov_y=60");
  v->add_option("--window", f->window, "window size WxH (default: fit the panel and three views to the screen)");
  v->add_option("--keys", f->o.keys, "scripted key presses, one a frame: n p (technique), r e (views), c (camera), "
                                     "a d (orbit 15 degrees), + - (zoom), s (screenshot), h (help), q (quit)");
  v->add_flag("--show-help", f->o.showHelp, "start with the help overlay open");
  v->add_option("--frames", f->o.frames, "scripted run: stop after N frames")->check(aboveZero("100"));
  v->add_option("--seconds", f->o.seconds, "scripted run: stop after S seconds")->check(aboveZero("5"));
  v->add_option("--screenshot", f->o.screenshot, "PNG written when a scripted run stops");
  v->add_option("--region", f->o.region, "what the screenshot holds: window | technique (the technique view, "
                                         "one to one, comparable to `shadelab render`)")->capture_default_str();
  v->add_option("--progress-json", f->o.progressJson, "write the app's events as JSON lines to this file: the first frame, "
                                                     "each reference's first estimate, end (ms since its state began) and stop, "
                                                     "technique, shader, config and lesson changes, screenshots (tests and bench/lessons.py read it)");
  out.push_back({v, [f] { return runView(*f); }});
}

}  // namespace shadelab::cli
