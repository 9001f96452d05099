// GLSL constants and declarations that must agree with the C++ side. Sizes and offsets a
// technique computes (table sizes, LOD offsets) reach its shader as uniforms or texture sizes
// from the precompute, so they live only in C++; what GLSL needs at compile time (array sizes,
// enumerations, PI) is compared here, and every value the C++ side sets is declared with its type
// (tests/test_pixel_diff.cpp checks each branch's precomputed uniforms the same way).
#include <doctest/doctest.h>

#include <cmath>

#include "core/conventions.h"
#include "gl/shader.h"
#include "glsl_uniforms.h"
#include "render/gl_renderer.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

std::string programText(const Technique& t) {
  gl::ShaderLoader loader = labShaderLoader();
  selectTechnique(loader, t);
  return loader.load("common/frame_fs.glsl", gl::Api::Gl33Core).text;
}

}  // namespace

TEST_CASE("glsl constants: compile-time constants equal their C++ counterparts") {
  gl::ShaderLoader loader = labShaderLoader();
  const std::string lights = loader.readFile("scene/lights.glsl");
  CHECK(test::glslConstant(lights, "MAX_LIGHTS") == kMaxLights);
  CHECK(test::glslConstant(lights, "MAX_LIGHT_VERTICES") == kMaxLightVertices);
  CHECK(test::glslConstant(lights, "LIGHT_VERTEX_SLOTS") == kMaxLights * kMaxLightVertices);
  // The kinds' constants are generated from the C++ list (scene/light_kinds.glsl).
  const std::string kinds = loader.readFile("scene/light_kinds.glsl");
  CHECK(test::glslConstant(kinds, "LIGHT_POINT") == int(LightKind::Point));
  CHECK(test::glslConstant(kinds, "LIGHT_SPHERE") == int(LightKind::Sphere));
  CHECK(test::glslConstant(kinds, "LIGHT_DISC") == int(LightKind::Disc));
  const std::string scene = loader.readFile("scene/scene.glsl");
  CHECK(test::glslConstant(scene, "OBJECT_SPHERE") == int(ObjectKind::Sphere));
  CHECK(test::glslConstant(scene, "OBJECT_PLANE") == int(ObjectKind::Plane));
  CHECK(test::glslConstant(scene, "OBJECT_TORUS") == int(ObjectKind::Torus));
  CHECK(float(test::glslConstant(loader.readFile("common/constants.glsl"), "PI")) == conv::kPi);
}

TEST_CASE("glsl constants: uniform arrays hold the largest the C++ side sends") {
  // A longer array than the shader declares is cut silently by glUniform3fv.
  const Technique& sh = findTechnique("sh-irradiance");
  const auto shU = test::glslUniforms(programText(sh));
  const int maxOrder = int(sh.param("order")->max);
  REQUIRE(shU.count("u_shIrradiance"));
  CHECK(shU.at("u_shIrradiance").arrayLength == maxOrder * maxOrder);  // index l(l+1)+m, l < order
  REQUIRE(shU.count("u_rhM"));
  CHECK(shU.at("u_rhM").arrayLength == 16);  // R&H 2001 eq. 12: a 4x4 matrix
  const auto cube = test::glslUniforms(programText(findTechnique("ambient-cube")));
  REQUIRE(cube.count("u_ambientCube"));
  CHECK(cube.at("u_ambientCube").arrayLength == 6);  // +-x, +-y, +-z
  const auto lights = test::glslUniforms(programText(findTechnique("lambert")));
  for (const char* n : {"u_lightKind", "u_lightPosition", "u_lightDirection", "u_lightRadius", "u_lightEmission",
                        "u_lightTwoSided", "u_lightVertexCount"}) {
    CAPTURE(n);
    REQUIRE(lights.count(n));
    CHECK(lights.at(n).arrayLength == -1);  // MAX_LIGHTS, compared with kMaxLights above
  }
  REQUIRE(lights.count("u_lightVertex"));
  CHECK(lights.at("u_lightVertex").arrayLength == -1);  // MAX_LIGHTS * MAX_LIGHT_VERTICES
}

TEST_CASE("glsl constants: every parameter's uniform is declared with its type") {
  // glUniform of the wrong type, or of a name the shader lacks, does nothing: the shader would
  // use 0 while the twin uses the value.
  for (const Technique& t : techniques()) {
    const auto u = test::glslUniforms(programText(t));
    for (const ParamSpec& p : t.params) {
      CAPTURE(t.name);
      CAPTURE(p.name);
      const auto it = u.find("u_" + p.name);
      REQUIRE_MESSAGE(it != u.end(), t.glsl << " does not declare uniform u_" << p.name);
      CHECK(it->second.type == test::glslTypeOf(p.type));
      CHECK(it->second.arrayLength == 0);
    }
  }
}
