// The classroom app in a browser tab: the same ViewApp (state, registry-generated panel, GLSL
// through WebGL 2 = GLES 3.0, display transform) on a canvas, driven by a timer instead of a
// blocking loop. The page's URL query picks what it shows (index.html?technique=lambert):
//   technique=NAME   the technique (as technique.name in the config)
//   config=FILE      a config under config/ (default.toml), e.g. lessons/01-....toml
//   set=KEY=VALUE    any config key, as `shadelab render --set` (repeatable)
//   keys=...         scripted key presses, one a frame (as `shadelab view --keys`)
//   test=1           the CTest mode (tests/web_test.py): every technique from the first, each
//                    technique's float read-back POSTed to /result, then /done
//   test_count=N     test mode: the first N techniques only
//   test_gain=G      test only: the frame shader's output times G (the proof the test can fail)
#include <emscripten.h>
#include <emscripten/html5.h>

#include <cstdio>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "classroom/view_app.h"
#include "core/error.h"
#include "technique/registry.h"
#include "core/paths.h"

using namespace shadelab;

EM_JS(void, web_status, (const char* text), { Module.shadelabStatus(UTF8ToString(text)); });
EM_JS(void, web_post, (const char* path, const float* data, int count), {
  const body = HEAPF32.slice(data >> 2, (data >> 2) + count);
  fetch(UTF8ToString(path), {method: 'POST', body: body.buffer});
});
EM_JS(int, web_window_width, (), { return window.innerWidth; });
EM_JS(int, web_window_height, (), { return window.innerHeight; });

namespace {

std::string decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') out += ' ';
    else if (s[i] == '%' && i + 2 < s.size()) out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16)), i += 2;
    else out += s[i];
  }
  return out;
}

struct Page {
  std::unique_ptr<classroom::ViewApp> app;
  bool test = false;
  size_t count = 0;    // test mode: how many techniques (0: all)
  size_t next = 0;     // test mode: the technique whose read-back is awaited
  int waited = 0;      // frames spent on it
  int frames = 0;
  double mainMs = 0, readyMs = 0;  // since the page began to load: main() entered, the app made
};
Page page;

void post(const std::string& path, const std::vector<float>& v = {}) { web_post(path.c_str(), v.data(), int(v.size())); }

void tick(void*) {
  try {
    page.app->step();
  } catch (const std::exception& e) {
    web_status((std::string("error: ") + e.what()).c_str());
    if (page.test) post("/done?error=1");
    return;  // the loop stops: the page shows why
  }
  if (++page.frames == 1) {
    const double ms = emscripten_get_now();  // since the page began to load
    std::printf("web: first frame %.0f ms after the page began to load (main %.0f, app made %.0f)\n", ms, page.mainMs,
                page.readyMs);
    web_status(("first frame after " + std::to_string(int(ms)) + " ms").c_str());
    if (page.test)
      post("/timing?first_frame_ms=" + std::to_string(ms) + "&main_ms=" + std::to_string(page.mainMs) +
           "&ready_ms=" + std::to_string(page.readyMs));
  }
  if (page.test) {
    const classroom::LabState& s = page.app->state();
    const std::string name = techniques()[page.next].name;
    if (s.technique != page.next || ++page.waited > 200) {
      post("/result?name=" + name + "&failed=1");  // did not render (it fell back to another)
      page.waited = 1000;
    } else if (page.app->techniqueImageCurrent() && !page.app->techniqueImage().empty()) {
      const Image& img = page.app->techniqueImage();
      std::vector<float> rgb;
      rgb.reserve(img.pixels.size() * 3);
      for (const glm::vec3& p : img.pixels) rgb.insert(rgb.end(), {p.r, p.g, p.b});
      post("/result?name=" + name + "&w=" + std::to_string(img.width) + "&h=" + std::to_string(img.height), rgb);
      page.waited = 1000;
    }
    if (page.waited == 1000) {
      if (++page.next == (page.count ? std::min(page.count, techniques().size()) : techniques().size())) {
        post("/done");
        return;
      }
      page.waited = 0;
      page.app->selectTechnique(page.next);
    }
  }
  emscripten_async_call(tick, nullptr, page.test ? 0 : 16);
}

}  // namespace

int main(int argc, char** argv) {
  page.mainMs = emscripten_get_now();  // the wasm compiled and the data package in its file system
  classroom::ViewOptions o;
  o.config = shadelab::dataDir() + "/config/default.toml";
  double gain = 1;
  if (argc > 1) {
    std::string q = argv[1];
    if (!q.empty() && q[0] == '?') q.erase(0, 1);
    size_t at = 0;
    while (at <= q.size()) {
      const size_t amp = std::min(q.find('&', at), q.size());
      const std::string item = q.substr(at, amp - at);
      at = amp + 1;
      const size_t eq = item.find('=');
      if (item.empty() || eq == std::string::npos) continue;
      const std::string k = decode(item.substr(0, eq)), v = decode(item.substr(eq + 1));
      if (k == "technique") o.overrides.push_back("technique.name='" + v + "'");
      else if (k == "config") o.config = shadelab::dataDir() + "/config/" + v;
      else if (k == "set") o.overrides.push_back(v);
      else if (k == "keys") o.keys = v;
      else if (k == "test") page.test = v == "1";
      else if (k == "test_count") page.count = size_t(std::stoul(v));
      else if (k == "test_gain") gain = std::stod(v);
    }
  }
  if (page.test) o.overrides.push_back("technique.name='" + techniques()[0].name + "'");
  o.windowWidth = std::max(640, web_window_width()), o.windowHeight = std::max(480, web_window_height());
  try {
    page.app = std::make_unique<classroom::ViewApp>(o);
    page.readyMs = emscripten_get_now();
    if (gain != 1) {
      // A patched copy of the frame shader, its output scaled: the CTest's proof that a shader
      // 1% off fails the comparison.
      gl::ShaderLoader& l = page.app->shaderLoader();
      std::string fs = l.readFile("common/frame_fs.glsl");
      fs = std::regex_replace(fs, std::regex(R"(fragColor = vec4\(renderPixel\(f, o, pixel\), 1\.0\);)"),
                              "fragColor = vec4(" + std::to_string(gain) + " * renderPixel(f, o, pixel), 1.0);");
      l.setOverride("common/frame_fs.glsl", fs);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "web: %s\n", e.what());
    web_status((std::string("error: ") + e.what()).c_str());
    if (page.test) post("/done?error=1");
    return 1;
  }
  emscripten_async_call(tick, nullptr, 0);
  return 0;
}
