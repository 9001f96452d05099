// A GL backend (OSMesa, EGL) rendering a job: its programs, environment texture and target.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gl/context.h"
#include "gl/resources.h"
#include "gl/shader.h"
#include "render/frame.h"

namespace shadelab {

// The folder of GLSL sources: $SHADELAB_GLSL_DIR, else the source tree's glsl/.
std::string defaultGlslRoot();
// A loader of the lab's GLSL: glsl/ and the files generated from C++ tables
// (scene/light_kinds.glsl from the light kinds).
gl::ShaderLoader labShaderLoader(const std::string& glslRoot = defaultGlslRoot());
// Points `loader` at t's shader: "@technique" names its file, and the generated
// technique/choices.glsl holds choiceConstantsGlsl(t), so a shader tests a choice by its
// option's name (u_map == MAP_CUBE) as the twin does (ParamValues::choice), never by an index.
void selectTechnique(gl::ShaderLoader& loader, const Technique& t);
// `const int <PARAM>_<OPTION> = i;` for each choice parameter of t and each of its options, the
// names upper-cased with every run of other characters as one '_' ("octahedral-ea": MAP_OCTAHEDRAL_EA).
std::string choiceConstantsGlsl(const Technique& t);

// A GL backend with its programs, environment texture and render target.
class GlRenderer {
 public:
  explicit GlRenderer(const std::string& backend, const std::string& glslRoot = defaultGlslRoot());
  // Renders inside a context someone else owns (the classroom app's window); it must outlive this.
  explicit GlRenderer(gl::Context& context, const std::string& glslRoot = defaultGlslRoot());
  ~GlRenderer();
  gl::ShaderLoader& loader() { return loader_; }
  const std::string& description() const { return context_->description(); }
  void clearPrograms() { programs_.clear(); }
  // Recompiles t's program from the files on disk; on failure throws Error and keeps the old one.
  void rebuild(const Technique& t);
  // The files t's program is built from (for watching them), as the loader names them.
  std::vector<std::string> sourceFiles(const Technique& t);
  unsigned targetTexture() const { return target_ ? target_->texture() : 0; }
  // Compiles (once per technique) and uploads what the job needs; throws Error on failure.
  void prepare(const RenderJob& job, const Precomputed& pre);
  void draw();  // one frame, finished (glFinish)
  Image read();
  Image render(const RenderJob& job, const Precomputed& pre);
 private:
  gl::Program& program(const Technique& t);
  std::unique_ptr<gl::Context> ownedContext_;
  gl::Context* context_;
  gl::ShaderLoader loader_;
  std::map<std::string, std::unique_ptr<gl::Program>> programs_;
  const Environment* uploadedEnv_ = nullptr;
  std::unique_ptr<gl::GpuTexture> envTexture_;
  std::map<std::string, std::unique_ptr<gl::GpuTexture>> preTextures_;
  std::map<std::string, std::unique_ptr<gl::GpuCubeTexture>> preCubes_;
  std::unique_ptr<gl::FloatTarget> target_;
  std::unique_ptr<gl::FullscreenTriangle> triangle_;
  unsigned preparedProgram_ = 0;  // draw() uses it: others (the app's views) may change the program
};

}  // namespace shadelab
