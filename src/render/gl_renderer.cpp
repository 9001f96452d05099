#include <cctype>
#include <cstdlib>

#include "core/error.h"
#include "render/gl_renderer.h"
#include "core/paths.h"

namespace shadelab {

std::string defaultGlslRoot() {
  if (const char* d = std::getenv("SHADELAB_GLSL_DIR"); d && *d) return d;
  return shadelab::dataDir() + "/glsl";
}


GlRenderer::GlRenderer(const std::string& backend, const std::string& glslRoot)
    : ownedContext_(gl::createContext(backend)), context_(ownedContext_.get()), loader_(labShaderLoader(glslRoot)) {
  triangle_ = std::make_unique<gl::FullscreenTriangle>();
}

GlRenderer::GlRenderer(gl::Context& context, const std::string& glslRoot)
    : context_(&context), loader_(labShaderLoader(glslRoot)) {
  context_->makeCurrent();
  triangle_ = std::make_unique<gl::FullscreenTriangle>();
}

GlRenderer::~GlRenderer() {
  context_->makeCurrent();  // GL objects go with their own context
  programs_.clear();
  envTexture_.reset();
  preTextures_.clear();
  preCubes_.clear();
  target_.reset();
  triangle_.reset();
}

gl::ShaderLoader labShaderLoader(const std::string& glslRoot) {
  gl::ShaderLoader loader(glslRoot);
  loader.setGenerated("scene/light_kinds.glsl", lightKindsGlsl());
  return loader;
}

std::string choiceConstantsGlsl(const Technique& t) {
  const auto glslName = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (std::isalnum(static_cast<unsigned char>(c)))
        out += char(std::toupper(static_cast<unsigned char>(c)));
      else if (!out.empty() && out.back() != '_')
        out += '_';
    }
    while (!out.empty() && out.back() == '_') out.pop_back();
    return out;
  };
  std::string text = "// Generated from the registry row of " + t.name + " (render/gl_renderer.cpp: choiceConstantsGlsl).\n";
  for (const ParamSpec& p : t.params)
    for (size_t i = 0; i < p.choices.size(); ++i)
      text += "const int " + glslName(p.name) + "_" + glslName(p.choices[i]) + " = " + std::to_string(i) + ";\n";
  return text;
}

void selectTechnique(gl::ShaderLoader& loader, const Technique& t) {
  loader.setAlias("@technique", t.glsl);
  loader.setGenerated("technique/choices.glsl", choiceConstantsGlsl(t));
}

// The lights as the uniform arrays of glsl/scene/lights.glsl (packLights; absent ones are
// optimised out). The arrays are set from element 0, so "name[0]" is asked for.
static void setLightUniforms(const gl::Program& prog, std::span<const Light> lights) {
  const LightUniforms u = packLights(lights);
  gl::setUniform(prog.uniform("u_lightCount"), u.count);
  gl::setUniform(prog.uniform("u_lightKind[0]"), u.kind);
  gl::setUniform(prog.uniform("u_lightPosition[0]"), u.position);
  gl::setUniform(prog.uniform("u_lightDirection[0]"), u.direction);
  gl::setUniform(prog.uniform("u_lightRadius[0]"), u.radius);
  gl::setUniform(prog.uniform("u_lightEmission[0]"), u.emission);
  gl::setUniform(prog.uniform("u_lightTwoSided[0]"), u.twoSided);
  gl::setUniform(prog.uniform("u_lightVertexCount[0]"), u.vertexCount);
  gl::setUniform(prog.uniform("u_lightVertex[0]"), u.vertex);
  gl::setUniform(prog.uniform("u_lightOwn[0]"), u.own);
}

gl::Program& GlRenderer::program(const Technique& t) {
  auto& p = programs_[t.name];
  if (!p) {
    selectTechnique(loader_, t);
    try {
      p = std::make_unique<gl::Program>(loader_.load("common/fullscreen_vs.glsl", context_->api()),
                                        loader_.load("common/frame_fs.glsl", context_->api()));
    } catch (...) {
      programs_.erase(t.name);
      throw;
    }
  }
  return *p;
}

void GlRenderer::rebuild(const Technique& t) {
  context_->makeCurrent();
  selectTechnique(loader_, t);
  auto fresh = std::make_unique<gl::Program>(loader_.load("common/fullscreen_vs.glsl", context_->api()),
                                             loader_.load("common/frame_fs.glsl", context_->api()));
  programs_[t.name] = std::move(fresh);
}

std::vector<std::string> GlRenderer::sourceFiles(const Technique& t) {
  selectTechnique(loader_, t);
  std::vector<std::string> files = loader_.load("common/fullscreen_vs.glsl", context_->api()).files;
  for (std::string& f : loader_.load("common/frame_fs.glsl", context_->api()).files) files.push_back(std::move(f));
  return files;
}

void GlRenderer::prepare(const RenderJob& job, const Precomputed& pre) {
  context_->makeCurrent();
  gl::Program& prog = program(*job.technique);
  if (uploadedEnv_ != job.env || !envTexture_) {
    envTexture_ = std::make_unique<gl::GpuTexture>(job.env->map);
    uploadedEnv_ = job.env;
  }
  preTextures_.clear();
  preCubes_.clear();
  for (const auto& [name, tex] : pre.textures) preTextures_[name] = std::make_unique<gl::GpuTexture>(tex);
  for (const auto& [name, tex] : pre.cubes) preCubes_[name] = std::make_unique<gl::GpuCubeTexture>(tex);
  if (!target_ || target_->width() != job.width || target_->height() != job.height)
    target_ = std::make_unique<gl::FloatTarget>(job.width, job.height);
  gl::useProgram(prog.id());
  preparedProgram_ = prog.id();
  auto u = [&](const char* n) { return prog.uniform(n); };
  const CameraFrame f = cameraFrame(job.camera, job.width, job.height);
  gl::setUniform(u("u_camOrigin"), f.origin);
  gl::setUniform(u("u_camRight"), f.right);
  gl::setUniform(u("u_camUp"), f.up);
  gl::setUniform(u("u_camForward"), f.forward);
  gl::setUniform(u("u_tanHalfFov"), f.tanHalfFov);
  gl::setUniform(u("u_aspect"), f.aspect);
  gl::setUniform(u("u_resolution"), f.size);
  gl::setUniform(u("u_objectKind"), int(job.object.kind));
  gl::setUniform(u("u_objectCenter"), job.object.center);
  gl::setUniform(u("u_objectRadius"), job.object.radius);
  gl::setUniform(u("u_objectMinorRadius"), job.object.minorRadius);
  gl::setUniform(u("u_quantityToRadiance"), quantityToRadiance(job.technique->quantity));
  gl::setUniform(u("u_drawLights"), int(job.drawLights));
  gl::setUniform(u("u_env"), 0);
  gl::setUniform(u("u_envSize"), glm::vec2(job.env->map.width(), job.env->map.height()));
  gl::setUniform(u("u_envMaxLevel"), float(job.env->map.maxLevel()));
  gl::setUniform(u("u_envFromWorld"), job.env->envFromWorld);
  setLightUniforms(prog, shadedLights(job));
  for (const auto& [name, value] : job.params.all()) gl::setUniform(prog.uniform("u_" + name), value);
  for (const auto& [name, v] : pre.vec3s) gl::setUniform(prog.uniform(name), v);
  for (const auto& [name, v] : pre.floats) gl::setUniform(prog.uniform(name), v);
  for (const auto& [name, v] : pre.vec3Arrays) gl::setUniform(prog.uniform(name), v);
  int unit = 1;
  for (const auto& [name, tex] : preTextures_) {
    tex->bind(unit);
    gl::setUniform(prog.uniform(name), unit++);
  }
  for (const auto& [name, tex] : preCubes_) {
    tex->bind(unit);
    gl::setUniform(prog.uniform(name), unit++);
  }
  // Bound after every upload: creating a texture binds it to the active unit.
  envTexture_->bind(0);
}

void GlRenderer::draw() {
  target_->bind();
  gl::useProgram(preparedProgram_);
  // Bound again: between prepare() and draw() others (the app's views, ImGui) may bind textures.
  envTexture_->bind(0);
  int unit = 1;
  for (const auto& [name, t] : preTextures_) t->bind(unit++);
  for (const auto& [name, t] : preCubes_) t->bind(unit++);  // the units prepare() gave them
  triangle_->draw();
  gl::finish();
}

Image GlRenderer::read() { return target_->read(); }

Image GlRenderer::render(const RenderJob& job, const Precomputed& pre) {
  prepare(job, pre);
  draw();
  return read();
}

}  // namespace shadelab
