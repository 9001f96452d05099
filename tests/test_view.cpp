// The classroom app's pieces that need no window: its GLSL display transform against the C++
// one, the orbit camera, the file watch behind hot reload.
#include <doctest/doctest.h>
#include <glad/gl.h>

#include <cmath>
#include <thread>

#include "classroom/state.h"
#include "core/image.h"
#include "gl/resources.h"
#include "gl/shader.h"
#include "gl/window.h"
#include "helpers.h"
#include "render/gl_renderer.h"
#include "core/conventions.h"

using namespace shadelab;

namespace {

// Runs glsl/common/view_fs.glsl (display.glsl inside) over an image into a float target.
Image displayOnGpu(gl::Context& ctx, gl::ShaderLoader& loader, const Image& linear, float ev, ToneMap op) {
  ctx.makeCurrent();
  gl::Program prog(loader.load("common/fullscreen_vs.glsl", ctx.api()), loader.load("common/view_fs.glsl", ctx.api()));
  gl::ImageTexture tex(linear);
  gl::FloatTarget target(linear.width, linear.height);
  gl::FullscreenTriangle tri;
  target.bind();
  gl::useProgram(prog.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, tex.id());
  gl::setUniform(prog.uniform("u_image"), 0);
  gl::setUniform(prog.uniform("u_viewOrigin"), glm::vec2(0.0f));
  gl::setUniform(prog.uniform("u_viewSize"), glm::vec2(linear.width, linear.height));
  gl::setUniform(prog.uniform("u_linear"), 1);
  gl::setUniform(prog.uniform("u_exposure"), ev);
  gl::setUniform(prog.uniform("u_toneMap"), int(op));
  tri.draw();
  gl::finish();
  return target.read();
}

// Radiance from 1e-4 to ~1e3 on a log scale, per channel offset, plus zero and a negative.
Image radianceRamp() {
  Image img(64, 8);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float v = std::pow(10.0f, -4.0f + 7.0f * (x + img.width * y) / float(img.width * img.height));
      img.at(x, y) = glm::vec3(v, v * 0.5f, v * 1.7f);
    }
  img.at(0, 0) = glm::vec3(0.0f);
  img.at(1, 0) = glm::vec3(-1.0f, 0.0f, 2.0f);
  return img;
}

float maxDifference(const Image& gpu, const Image& linear, float ev, ToneMap op) {
  float worst = 0;
  for (int y = 0; y < linear.height; ++y)
    for (int x = 0; x < linear.width; ++x) {
      const glm::vec3 d = glm::abs(gpu.at(x, y) - displayTransform(linear.at(x, y), ev, op));
      worst = std::max({worst, d.r, d.g, d.b});
    }
  return worst;
}

}  // namespace

// Named tolerance: far under half an 8-bit step (2e-3), so the app's views and `render`'s PNGs
// round to the same bytes but at boundaries; GPU exp2/pow are within ulps of libm's.
constexpr float kDisplayTwinTolerance = 1e-4f;

TEST_CASE("view: the GLSL display transform is the twin of displayTransform() - every tone map") {
  for (const char* backend : {"osmesa", "egl"}) {
    CAPTURE(backend);
    auto ctx = gl::createContext(backend);
    gl::ShaderLoader loader(defaultGlslRoot());
    const Image linear = radianceRamp();
    for (ToneMap op : {ToneMap::Clamp, ToneMap::Reinhard, ToneMap::Aces})
      for (float ev : {-2.0f, 0.0f, 1.5f}) {
        CAPTURE(toneMapName(op));
        CAPTURE(ev);
        CHECK(maxDifference(displayOnGpu(*ctx, loader, linear, ev, op), linear, ev, op) < kDisplayTwinTolerance);
      }
    // The tolerance catches a slightly different curve (ACES 2.51 -> 2.55).
    std::string text = loader.readFile("common/display.glsl");
    text.replace(text.find("2.51 * x"), 8, "2.55 * x");
    loader.setOverride("common/display.glsl", text);
    CHECK(maxDifference(displayOnGpu(*ctx, loader, linear, 0.0f, ToneMap::Aces), linear, 0.0f, ToneMap::Aces) >
          kDisplayTwinTolerance);
  }
}

TEST_CASE("view: the orbit keeps the config's camera exactly until moved - and its distance when orbiting") {
  Camera c;
  c.position = {0.3f, 0.6f, 3.2f};
  c.target = {0.1f, -0.2f, 0.0f};
  classroom::Orbit o = classroom::Orbit::from(c);
  CHECK(o.position() == c.position);  // the view test compares the window with `render`
  const float d = glm::length(c.position - c.target);
  o.drag(40, -25);
  CHECK(o.moved);
  CHECK(glm::length(o.position() - c.target) == doctest::Approx(d).epsilon(1e-5));
  o.drag(0, 1e5f);  // pitch stops short of the pole, where the camera's up is undefined
  CHECK(std::abs(glm::normalize(o.position() - c.target).y) < 0.9999f);
  o.zoom(1);
  CHECK(glm::length(o.position() - c.target) == doctest::Approx(0.9 * d).epsilon(1e-5));
  o.drag(0, -1e5f);  // back down, then the same drag yaw once round is the same place
  const glm::vec3 p = o.position();
  o.drag(float(2 * conv::kPiD / 0.01), 0);
  CHECK(glm::length(o.position() - p) < 1e-4f);
}

TEST_CASE("view: the file watch reports an edit once - and a missing file as no edit") {
  const std::string dir = test::tmpDir("watch");
  const std::string f = test::writeFile(dir + "/a.toml", "x = 1\n");
  classroom::FileWatch w(std::chrono::milliseconds(0));
  w.watch({f, dir + "/missing.toml"});
  CHECK_FALSE(w.changed());
  std::filesystem::last_write_time(f, std::filesystem::last_write_time(f) + std::chrono::seconds(2));
  CHECK(w.changed());
  CHECK_FALSE(w.changed());
  // An edit, then the list watched again before a poll (the app re-watches its shaders on a config
  // reload): the edit is still reported.
  std::filesystem::last_write_time(f, std::filesystem::last_write_time(f) + std::chrono::seconds(2));
  w.watch({f});
  CHECK(w.changed());
}
