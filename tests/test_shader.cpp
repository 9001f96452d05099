// The shader loader: #version added per API, #include resolved once with cycle detection, and
// driver messages mapped back to file:line; a broken program never renders.
#include <doctest/doctest.h>

#include "config/config.h"
#include "gl/shader.h"
#include "helpers.h"
#include "render/gl_renderer.h"
#include "technique/registry.h"

using namespace shadelab;
using test::errorOf;

static std::string glslTree() {
  const std::string root = test::tmpDir("glsl-tree") + "/glsl";
  std::filesystem::create_directories(root + "/lib");
  test::writeFile(root + "/main.glsl", "// main\n#include \"lib/a.glsl\"\n#include \"lib/b.glsl\"\nvoid main() {}\n");
  test::writeFile(root + "/lib/a.glsl", "#include \"b.glsl\"\nfloat a() { return b(); }\n");
  test::writeFile(root + "/lib/b.glsl", "float b() { return 1.0; }\n");
  test::writeFile(root + "/cycle1.glsl", "#include \"cycle2.glsl\"\n");
  test::writeFile(root + "/cycle2.glsl", "// two\n#include \"cycle1.glsl\"\n");
  test::writeFile(root + "/missing.glsl", "\n\n#include \"nowhere.glsl\"\n");
  test::writeFile(root + "/versioned.glsl", "#version 450\n");
  return root;
}

TEST_CASE("shader loader: version per API - includes once - #line per file") {
  gl::ShaderLoader loader(glslTree());
  const gl::ShaderSource core = loader.load("main.glsl", gl::Api::Gl33Core);
  CHECK(core.text.rfind("#version 330 core\n", 0) == 0);
  const gl::ShaderSource es = loader.load("main.glsl", gl::Api::Gles30);
  CHECK(es.text.rfind("#version 300 es\nprecision highp float;", 0) == 0);
  REQUIRE(core.files.size() == 3);  // b.glsl is included twice but expanded once
  CHECK(core.files[0] == "glsl/main.glsl");
  CHECK(core.files[1] == "glsl/lib/a.glsl");
  CHECK(core.files[2] == "glsl/lib/b.glsl");
  CHECK(core.text.find("#line 200001 2\nfloat b()") != std::string::npos);
  CHECK(core.text.find("#line 100002 1\nfloat a()") != std::string::npos);   // back in a.glsl after b
  CHECK(core.text.find("#line 4 0\nvoid main()") != std::string::npos);  // back in main
}

TEST_CASE("shader loader: cycles - missing includes and #version are errors at file:line") {
  gl::ShaderLoader loader(glslTree());
  CHECK(errorOf([&] { loader.load("cycle1.glsl", gl::Api::Gl33Core); }) ==
        "glsl/cycle2.glsl:2: include cycle: cycle1.glsl -> cycle2.glsl -> cycle1.glsl");
  CHECK(errorOf([&] { loader.load("missing.glsl", gl::Api::Gl33Core); }) ==
        "glsl/missing.glsl:3: cannot find include \"nowhere.glsl\"");
  CHECK(errorOf([&] { loader.load("versioned.glsl", gl::Api::Gl33Core); }).find("glsl/versioned.glsl:1: remove #version") == 0);
}

TEST_CASE("shader loader: driver logs are mapped to file:line for Mesa and NVIDIA formats") {
  const std::vector<std::string> files = {"glsl/a.glsl", "glsl/b.glsl"};
  CHECK(gl::mapDriverLog("1:100012(5): error: syntax error", files) == "glsl/b.glsl:12:5: error: syntax error\n");
  // Mesa names source 0 for some errors in included files: the line number still tells.
  CHECK(gl::mapDriverLog("0:100012(5): error: x", files) == "glsl/b.glsl:12:5: error: x\n");
  CHECK(gl::mapDriverLog("0(7) : error C0000: syntax error", files) == "glsl/a.glsl:7 : error C0000: syntax error\n");
}

static RenderJob smallJob(const Technique& t, const Environment& env) {
  RenderJob j;
  j.technique = &t;
  j.params = ParamValues(t.params);
  j.width = 64;
  j.height = 36;
  j.env = &env;
  return j;
}

TEST_CASE("shader: a compile error names the technique's file and line - nothing renders - the fix renders") {
  const Environment env = makeEnvironment(Image(64, 32, glm::vec3(1.0f)), 0, 0, "flat");
  const Technique& t = findTechnique("equirect-mirror");
  for (const char* backend : {"osmesa", "egl"}) {
    CAPTURE(backend);
    GlRenderer r(backend);
    std::string text = r.loader().readFile(t.glsl);
    const size_t at = text.find("vec3 shade(Surface s)");
    REQUIRE(at != std::string::npos);
    const int line = 1 + int(std::count(text.begin(), text.begin() + at, '\n'));
    text.insert(at, "vec3 broken() { return undefined_thing; }\n");
    r.loader().setOverride(t.glsl, text);
    const RenderJob job = smallJob(t, env);
    const std::string e = errorOf([&] { r.render(job, {}); });
    CHECK(e.find("glsl/" + t.glsl + ":" + std::to_string(line) + ":") == 0);
    CHECK(e.find("driver log") != std::string::npos);
    r.loader().clearOverrides();
    const Image img = r.render(job, {});
    CHECK(img.at(10, 10).x == doctest::Approx(1.0f));
  }
}

TEST_CASE("gl: an unknown backend is named - contexts report API and driver") {
  CHECK(errorOf([] { gl::createContext("vulkan"); }).find("unknown GL backend 'vulkan'") == 0);
  for (const char* backend : {"osmesa", "egl", "egl-gl"}) {
    CAPTURE(backend);
    const auto ctx = gl::createContext(backend);
    CHECK(ctx->description().find(backend) == 0);
    CHECK(ctx->api() == (std::string(backend) == "egl" ? gl::Api::Gles30 : gl::Api::Gl33Core));
  }
}
