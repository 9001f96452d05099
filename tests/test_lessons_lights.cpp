// The app's pieces without a window: lights drawn as shapes on both paths, the lights saved into
// a config and read back, the move along an arc, the progressive reference (its last pass is the
// full render), and every lesson config loads.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include <omp.h>

#include "frame_check.h"
#include "core/lesson_list.h"
#include "config/config.h"
#include "classroom/lights_edit.h"
#include "classroom/progressive.h"
#include "core/diff.h"
#include "helpers.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/cpu_renderer.h"
#include "technique/registry.h"
#include "core/paths.h"

using namespace shadelab;

namespace {

const Environment& cityEnv() {
  static const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 0.0f, 0.0f);
  return env;
}

RenderJob litJob(const Technique& t) {
  RenderJob j;
  j.technique = &t;
  j.params = ParamValues(t.params);
  j.camera = Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45};
  j.width = 320, j.height = 180;
  j.env = &cityEnv();
  Light s;
  s.kind = LightKind::Sphere, s.position = {1.2f, 0.6f, 0.8f}, s.radius = 0.3f, s.emission = {8, 7, 6};
  Light d;
  d.kind = LightKind::Disc, d.position = {-1.0f, 0.9f, 0.5f}, d.radius = 0.35f, d.direction = glm::normalize(glm::vec3(1, -0.5f, 0.5f));
  d.emission = {3, 3, 4};
  j.lights = {s, d};
  j.drawLights = true;
  return j;
}
}  // namespace

TEST_CASE("lights drawn: GL and the CPU twin draw the sphere and disc lights the same") {
  const Technique& t = findTechnique("sphere-light-exact");
  const RenderJob job = litJob(t);
  test::checkGlAgainstTwin(job, t.tolerance);
  // The sphere light's centre pixel shows its radiance; without drawLights, the sky is there.
  const Image img = renderCpu(job, {});
  const CameraFrame f = cameraFrame(job.camera, job.width, job.height);
  const glm::vec3 v = job.lights[0].position - f.origin;
  const float x = glm::dot(v, f.right) / glm::dot(v, f.forward), y = glm::dot(v, f.up) / glm::dot(v, f.forward);
  const int px = int((x / (f.tanHalfFov * f.aspect) + 1) * 0.5f * job.width), py = int((1 - y / f.tanHalfFov) * 0.5f * job.height);
  CHECK(img.at(px, py).r == doctest::Approx(8.0f));
  RenderJob off = job;
  off.drawLights = false;
  CHECK(renderCpu(off, {}).at(px, py).r != doctest::Approx(8.0f));
}

TEST_CASE("lights drawn: the tolerance catches a light drawn in the wrong place on the GPU") {
  const Technique& t = findTechnique("sphere-light-exact");
  RenderJob job = litJob(t);
  GlRenderer gl("osmesa");
  const std::string file = "scene/lights/sphere.glsl";
  gl.loader().setOverride(file, [&] {
    std::string s = gl.loader().readFile(file);
    const std::string from = "intersectSphere(ro, rd, L.position, L.radius, t)";
    s.replace(s.find(from), from.size(), "intersectSphere(ro, rd, L.position, 1.1 * L.radius, t)");
    return s;
  }());
  gl.clearPrograms();
  CHECK(diffImages(gl.render(job, {}), renderCpu(job, {})).outlierFraction > t.tolerance.outlierFraction);
}

TEST_CASE("lights saved into the config: read back the same - other lines kept") {
  const std::string dir = test::tmpDir("lights-save");
  const std::string path = dir + "/c.toml";
  std::filesystem::copy_file(shadelab::dataDir() + "/config/default.toml", path,
                             std::filesystem::copy_options::overwrite_existing);
  {  // the default config's relative media path, made absolute for the copy
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const std::string from = "\"../media/world/city.exr\"";
    std::string quoted = "\"";
    quoted += test::mediaPath("world/city.exr");
    quoted += '"';
    text.replace(text.find(from), from.size(), quoted);
    std::ofstream(path) << text;
  }
  const LabConfig before = loadConfig(path, {}, registryCatalog());
  std::vector<Light> lights = litJob(findTechnique("lambert")).lights;
  classroom::saveLightsToConfig(path, lights);
  const LabConfig after = loadConfig(path, {}, registryCatalog());
  REQUIRE(after.lights.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    CHECK(after.lights[i].kind == lights[i].kind);
    CHECK(glm::length(after.lights[i].position - lights[i].position) < 1e-5f);
    CHECK(after.lights[i].radius == doctest::Approx(lights[i].radius));
    CHECK(glm::length(after.lights[i].emission - lights[i].emission) < 1e-4f);
    CHECK(glm::length(after.lights[i].direction - glm::normalize(lights[i].direction)) < 1e-5f);
  }
  CHECK(after.technique == before.technique);
  CHECK(after.camera.fovY == before.camera.fovY);
  classroom::saveLightsToConfig(path, {});
  CHECK(loadConfig(path, {}, registryCatalog()).lights.empty());  // none, not the default rig
}

TEST_CASE("lights on an arc: theta moves by the step - the distance stays") {
  Light L;
  L.position = glm::vec3(0, 1, 0) + 2.0f * glm::vec3(std::sin(0.7854f), std::cos(0.7854f), 0);
  const glm::vec3 p(0, 1, 0), n(0, 1, 0);
  CHECK(classroom::arcPlace(L, p, n).thetaDeg == doctest::Approx(45.0f).epsilon(1e-4));
  for (int i = 0; i < 8; ++i) classroom::moveOnArc(L, p, n, 5.0f);
  CHECK(classroom::arcPlace(L, p, n).thetaDeg == doctest::Approx(85.0f).epsilon(1e-4));
  CHECK(classroom::arcPlace(L, p, n).distance == doctest::Approx(2.0f).epsilon(1e-5));
  CHECK(L.position.z == doctest::Approx(0.0f).scale(1.0f));  // in the light's vertical plane
  for (int i = 0; i < 40; ++i) classroom::moveOnArc(L, p, n, 5.0f);
  CHECK(classroom::arcPlace(L, p, n).thetaDeg == doctest::Approx(180.0f).epsilon(1e-3));
}

TEST_CASE("progressive reference: coarse first - the last pass is the full render - cancel does not wait") {
  const Technique& t = findTechnique("sphere-light-exact");
  RenderJob job = litJob(t);
  job.width = 100, job.height = 60;
  auto env = std::make_shared<const Environment>(cityEnv());
  classroom::ProgressiveRender r;
  r.start(job, {}, env, true, 7);
  REQUIRE(r.wait());
  Image img;
  classroom::Progress p;
  REQUIRE(r.take(img, p));
  CHECK(p.done);
  CHECK(p.version == 7);
  CHECK(classroom::ProgressiveRender::firstStep(100, 60) == 32);  // 4 x 2 pixels first
  CHECK(p.passes == 6);
  CHECK(p.pixelsDone == p.pixels);
  const Image full = renderCpu(job, {}, true);
  CHECK(diffImages(img, full).maxAbs == 0.0f);  // the same pixels, the same arithmetic
  // A slow reference, replaced at once: start() and cancel() return without waiting for it.
  const Technique& g = findTechnique("glossy-cube");
  RenderJob slow = job;
  slow.technique = &g;
  slow.params = ParamValues(g.params);
  slow.width = 640, slow.height = 360;
  r.start(slow, precomputeFor(slow), env, true, 8);
  r.start(job, {}, env, false, 9);
  REQUIRE(r.wait());
  REQUIRE(r.take(img, p));
  CHECK(p.version == 9);
}

TEST_CASE("progressive reference: the first pass has at most kFirstPixels pixels") {
  using classroom::ProgressiveRender;
  for (const std::array<int, 3>& c : std::vector<std::array<int, 3>>{{640, 360, 128}, {320, 180, 64}, {1, 1, 1}, {4, 4, 1}, {5, 4, 2}, {1920, 1080, 512}}) {
    const int w = c[0], h = c[1], step = c[2];
    CAPTURE(w);
    CAPTURE(h);
    const int s = ProgressiveRender::firstStep(w, h);
    CHECK(s == step);
    CHECK(((w + s - 1) / s) * ((h + s - 1) / s) <= ProgressiveRender::kFirstPixels);
    if (s > 1) CHECK(((w + s / 2 - 1) / (s / 2)) * ((h + s / 2 - 1) / (s / 2)) > ProgressiveRender::kFirstPixels);  // the smallest such step
  }
}

TEST_CASE("progressive reference: a cancel stops the run before its threads' next pixel") {
  // A slow reference (ggx-split-sum's: tens of ms a pixel), cancelled in a pass whose rows hold
  // 10 pixels: a check per row would let each thread finish its row; one per pixel lets it
  // finish only the pixel it is in. Counted, not timed.
  const Technique& t = findTechnique("ggx-split-sum");
  RenderJob job = litJob(t);
  job.width = 160, job.height = 90;  // passes of step 64, 32, 16, ...
  auto env = std::make_shared<const Environment>(cityEnv());
  const Precomputed pre = precomputeFor(job);
  classroom::ProgressiveRender r;
  r.start(job, pre, env, true, 1);
  for (;;) {  // into the third pass (step 16), its first pixel done
    const classroom::LiveProgress l = r.live();
    REQUIRE(l.running);  // else the reference got too fast for this test: take a slower one
    if (l.pass >= 3 && l.passDone >= 1) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::vector<classroom::ProgressiveRender::Stopped> runs = r.stopAll(60000);
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].stopped);
  CHECK(runs[0].atEnd);
  CHECK(runs[0].pass >= 3);
  CHECK(runs[0].pixelsAfterCancel <= size_t(omp_get_max_threads()));
  CHECK(!r.running());
  CHECK(r.stopAll(0).empty());  // nothing left to stop
}

TEST_CASE("lessons: every lesson config loads - has a title and caption - and is found by name or number") {
  const std::vector<std::string> files = lessonFiles();
  CHECK(files.size() >= 17);
  for (const std::string& f : files) {
    CAPTURE(f);
    const LabConfig c = loadConfig(f, {}, registryCatalog());
    CHECK(!c.lesson.title.empty());
    CHECK(!c.lesson.caption.empty());
  }
  CHECK(lessonPath("16-sh-basis") == files[15]);
  CHECK(lessonPath("16") == files[15]);
  CHECK(test::errorOf([] { lessonPath("nope"); }).find("known: 01-radiometry") != std::string::npos);
}
