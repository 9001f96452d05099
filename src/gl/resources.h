// GL objects the lab needs: float textures with the CPU twin's own mip levels, an RGBA32F
// render target read back as linear RGB, a full-screen triangle, and typed uniforms.
#pragma once
#include <glm/glm.hpp>
#include <vector>

#include "core/image.h"
#include "core/params.h"
#include "core/texture.h"
#include "core/cube_texture.h"

namespace shadelab::gl {

class GpuTexture {
 public:
  // Uploads every level of tex as RGBA32F, with tex's wrap modes and LINEAR_MIPMAP_LINEAR.
  explicit GpuTexture(const Texture2D& tex);
  ~GpuTexture();
  GpuTexture(const GpuTexture&) = delete;
  GpuTexture& operator=(const GpuTexture&) = delete;
  void bind(int unit) const;
 private:
  unsigned id_ = 0;
};

// A GL cube texture: the six faces (GL order +X -X +Y -Y +Z -Z) with every level, RGBA32F.
// Sampled seamlessly: GL 3.3 contexts enable TEXTURE_CUBE_MAP_SEAMLESS at creation; GLES 3.0
// is seamless by specification.
class GpuCubeTexture {
 public:
  explicit GpuCubeTexture(const CubeTexture& tex);
  ~GpuCubeTexture();
  GpuCubeTexture(const GpuCubeTexture&) = delete;
  GpuCubeTexture& operator=(const GpuCubeTexture&) = delete;
  void bind(int unit) const;
 private:
  unsigned id_ = 0;
};

class FloatTarget {
 public:
  FloatTarget(int width, int height);  // throws Error when the FBO is incomplete
  ~FloatTarget();
  FloatTarget(const FloatTarget&) = delete;
  FloatTarget& operator=(const FloatTarget&) = delete;
  void bind() const;
  Image read() const;  // top row first (GL's bottom-up rows flipped), RGB
  int width() const { return w_; }
  int height() const { return h_; }
  unsigned texture() const { return color_; }  // the RGBA32F colour attachment
 private:
  unsigned fbo_ = 0, color_ = 0;
  int w_, h_;
};

// Draws one triangle covering the viewport (the vertex shader builds it from gl_VertexID).
class FullscreenTriangle {
 public:
  FullscreenTriangle();
  ~FullscreenTriangle();
  void draw() const;
 private:
  unsigned vao_ = 0;
};

// Setting a uniform that the compiler removed (location -1) is a no-op, as in GL.
void setUniform(int location, const ParamValue& v);
void setUniform(int location, float v);
void setUniform(int location, int v);
void setUniform(int location, glm::vec2 v);
void setUniform(int location, glm::vec3 v);
void setUniform(int location, const glm::mat3& m);
void setUniform(int location, const std::vector<glm::vec3>& v);  // a vec3 array from element 0
void setUniform(int location, const std::vector<float>& v);      // a float array from element 0
void setUniform(int location, const std::vector<int>& v);        // an int (or bool) array from element 0
void useProgram(unsigned id);
void finish();  // glFinish: the frame is done when this returns

}  // namespace shadelab::gl
