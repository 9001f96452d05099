// The GGX split sum's first factor (Karis 2013, "Real Shading in Unreal Engine 4"): the
// environment convolved with the GGX lobe under the assumption n = v = r, stored as a cube chain
// whose level k holds one roughness, and the per-pixel reference that does not split. No GL.
//
// Prefiltered radiance at r for roughness alpha: P(r) = int L(l) D(h) (r.l)+ dl / int D(h) (r.l)+ dl,
// h = (r + l) / |r + l| (what importance sampling D with n = v = r estimates: its pdf over l is D / 4).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/conventions.h"
#include "core/cube_texture.h"
#include "core/image.h"
#include "glossy/prefilter.h"
#include "mapping/cubemap.h"

namespace shadelab::glossy {

// Roughness <-> mip level of the chain, L = levels - 1: linear lod = L r (glTF-IBL-Sampler), or
// quadratic lod = L r (2 - r) (filament: shaders' perceptualRoughnessToLod, cmgen's
// lodToPerceptualRoughness is its inverse r = 1 - sqrt(1 - lod / L)). GLSL twin: glsl/glossy/split_sum.glsl.
enum class RoughnessMip { Linear, Quadratic };
float lodForRoughness(float roughness, RoughnessMip m, float maxLevel);
double roughnessForLevel(int k, RoughnessMip m, int levels);

// How the levels are made: by the kernel itself over blocks of the base cube (prefilterGgxLobe:
// at n = v = r it is radial about r, so the Phong chain's filter takes it), by GGX importance
// sampling with filtered importance sampling (Krivanek & Colbert 2008; as cmgen), or by the exact
// convolution over every texel of the base cube. Against the exact convolution on city (128^2,
// 6 levels, 300 texels a level): blocks 0.06% to 0.3% per level, FIS at 64 samples 2.7% to 23%
// (its blurred taps bring bright texels in from outside the lobe), in about 1.2x FIS's time.
enum class GgxPrefilter { Blocks, Importance, Exact };
struct GgxChainSpec {
  int size = 128, levels = 6;
  RoughnessMip mip = RoughnessMip::Quadratic;
  GgxPrefilter method = GgxPrefilter::Blocks;
  int samples = 64;  // importance sampling: samples per texel
};
void checkSpec(const GgxChainSpec& s);  // throws Error when levels do not fit size
// box: the environment resampled into a cube of the chain's size, mip-mapped (the importance
// sampler reads its levels; the blocks and the exact convolution sum its level 0). Level 0 is box's level 0
// (roughness 0: the mirror).
CubeTexture prefilterGgx(const CubeTexture& box, const GgxChainSpec& s);

// P(r) by FIS from box's mip chain with `samples` Hammersley samples.
glm::dvec3 ggxPrefilterSampled(const CubeTexture& box, glm::dvec3 r, double alpha, int samples);

// A source for the exact integrals: every texel's direction and radiance times solid angle
// (float, as arrays). Texel-constant, or (equirect only) the map's bilinear function, as the
// techniques read it (GL_LINEAR, u repeated, v clamped): each texel then holds that function's
// mean over the texel (a 3 x 3 filter of the map, weights ~1/8, 3/4, 1/8 a side, its rows
// weighted by solid angle), and a cell of a cut texel reads the function at its centre
// (radianceAt). Texel-constant sums of a bilinear map are off by the filter's share: at roughness
// 0.1 on city (texels 0.006 rad, a lobe ~0.02 rad), 1.7e-2 rel RMSE where a sun's reflection
// lies within a few texels of the peak.
enum class Reconstruction { TexelConstant, Bilinear };
class TexelField {
 public:
  // Bilinear may take a factor x finer grid of texels over the same function (the reference's
  // quality and a small map's resampling: the function stays the map's, whatever the grid).
  static TexelField equirect(const Image& map, Reconstruction r = Reconstruction::TexelConstant, int factor = 1);
  static TexelField cube(const CubeTexture& c, int level);
  double texelAngle() const { return texelAngle_; }  // the largest texel's angular size, rad
  double halfDiagonal() const { return halfDiagonal_; }  // a bound on any texel's half angular diagonal, rad
  size_t size() const { return dx.size(); }
  bool isEquirect() const { return equirect_; }
  int width() const { return width_; }  // texels: the equirect grid's width, or a cube face's side
  int height() const { return height_; }
  std::vector<float> dx, dy, dz, lr, lg, lb, omega;  // direction; radiance x solid angle; solid angle
  // The radiance over texel i at `at` (a cell centre in the texel units subdivide and refine
  // pass): the bilinear function there, or the texel's constant.
  glm::dvec3 radianceAt(size_t i, glm::dvec2 at) const {
    if (map_.empty()) return glm::dvec3(lr[i], lg[i], lb[i]) / double(omega[i]);
    int ia, ib, ja, jb;
    double fx, fy;
    tapU(at.x, ia, ib, fx), tapV(at.y, ja, jb, fy);
    return (1.0 - fy) * ((1.0 - fx) * texel(ia, ja) + fx * texel(ib, ja)) + fy * ((1.0 - fx) * texel(ia, jb) + fx * texel(ib, jb));
  }
  // radianceAt at the centres of texel i's m x m sub-texels (subdivide's cells, in its order:
  // out[b m + a]), m <= kGridRadianceMax: each column's and row's taps found once, not once a cell.
  static constexpr int kGridRadianceMax = 64;
  void gridRadiance(size_t i, int m, glm::dvec3* out) const {
    if (map_.empty()) {
      std::fill(out, out + size_t(m) * m, glm::dvec3(lr[i], lg[i], lb[i]) / double(omega[i]));
      return;
    }
    const int x = int(i % size_t(width_)), y = int(i / size_t(width_));
    int ia[kGridRadianceMax], ib[kGridRadianceMax], ja[kGridRadianceMax], jb[kGridRadianceMax];
    double fx[kGridRadianceMax], fy[kGridRadianceMax];
    for (int a = 0; a < m; ++a) tapU(x + (a + 0.5) / m, ia[a], ib[a], fx[a]);
    for (int b = 0; b < m; ++b) tapV(y + (b + 0.5) / m, ja[b], jb[b], fy[b]);
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a)
        out[b * m + a] = (1.0 - fy[b]) * ((1.0 - fx[a]) * texel(ia[a], ja[b]) + fx[a] * texel(ib[a], ja[b])) +
                         fy[b] * ((1.0 - fx[a]) * texel(ia[a], jb[b]) + fx[a] * texel(ib[a], jb[b]));
  }
  // Texel i cut into m x m sub-texels: f(direction, exact solid angle, centre in texel units) at
  // each one's centre (equirect: (x, y) of the map; cube: (i, j) of the face).
  template <class F>
  void subdivide(size_t i, int m, F&& f) const {
    if (equirect_) {
      const int x = int(i % size_t(width_)), y = int(i / size_t(width_));
      const double dPhi = 2.0 * conv::kPiD / (double(width_) * m), dTheta = conv::kPiD / (double(height_) * m);
      // Each column's sin and cos of phi once, not once a row (m <= kMaxGrid q: on the stack below 64 x 4).
      constexpr int kStack = 256;
      double sp[kStack], cp[kStack];
      std::vector<double> heap(m > kStack ? 2 * size_t(m) : 0);
      double* sinPhi = m > kStack ? heap.data() : sp;
      double* cosPhi = m > kStack ? heap.data() + m : cp;
      for (int a = 0; a < m; ++a) {
        const double phi = (x * m + a + 0.5) * dPhi - conv::kPiD;
        sinPhi[a] = std::sin(phi), cosPhi[a] = std::cos(phi);
      }
      double cosTop = std::cos(y * m * dTheta);  // each row's upper edge is the one above's lower edge
      for (int b = 0; b < m; ++b) {
        const double t0 = (y * m + b) * dTheta, theta = t0 + 0.5 * dTheta, st = std::sin(theta), ct = std::cos(theta);
        const double cosBottom = std::cos(t0 + dTheta), omega = (cosTop - cosBottom) * dPhi;
        cosTop = cosBottom;
        for (int a = 0; a < m; ++a)
          f(glm::dvec3(st * sinPhi[a], ct, -st * cosPhi[a]), omega, glm::dvec2(x + (a + 0.5) / m, y + (b + 0.5) / m));
      }
      return;
    }
    const size_t nn = size_t(width_) * width_;
    const int face = int(i / nn), j = int((i % nn) / width_), ii = int(i % size_t(width_)), fine = width_ * m;
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a)
        f(texelDir(face, ii * m + a, j * m + b, fine), mapping::cubeTexelSolidAngle(ii * m + a, j * m + b, fine),
          glm::dvec2(ii + (a + 0.5) / m, j + (b + 0.5) / m));
  }
  // Texel i as a quadtree of cells, where m x m would not do (a lobe far narrower than a texel): while split(centre, halfExtent) holds (the cell's centre
  // direction and half its angular diagonal, rad), a cell is cut in four, at most kMaxDepth
  // times; each cell kept calls f(centre, its exact solid angle, its centre in texel units) once. The cells tile the texel,
  // so a kernel summed over them integrates the texel-constant source exactly in the limit.
  static constexpr int kMaxDepth = 20;
  template <class S, class F>
  void refine(size_t i, S&& split, F&& f) const {
    struct Cell {
      double a0, a1, b0, b1;
      int depth;
    };
    Cell stack[4 * kMaxDepth + 4];
    int sp = 0;
    int face = 0;
    if (equirect_) {
      const double x = double(i % size_t(width_)), y = double(i / size_t(width_));
      stack[sp++] = {x, x + 1.0, y, y + 1.0, 0};
    } else {
      const size_t nn = size_t(width_) * width_;
      face = int(i / nn);
      const double ii = double(i % size_t(width_)), jj = double((i % nn) / width_), s = 2.0 / width_;
      stack[sp++] = {ii * s - 1.0, (ii + 1.0) * s - 1.0, jj * s - 1.0, (jj + 1.0) * s - 1.0, 0};
    }
    while (sp > 0) {
      const Cell c = stack[--sp];
      glm::dvec3 d;
      double omega, half;
      if (equirect_) cellEquirect(c.a0, c.a1, c.b0, c.b1, d, omega, half);
      else cellCube(face, c.a0, c.a1, c.b0, c.b1, d, omega, half);
      if (c.depth < kMaxDepth && split(d, half)) {
        const double am = 0.5 * (c.a0 + c.a1), bm = 0.5 * (c.b0 + c.b1);
        stack[sp++] = {c.a0, am, c.b0, bm, c.depth + 1};
        stack[sp++] = {am, c.a1, c.b0, bm, c.depth + 1};
        stack[sp++] = {c.a0, am, bm, c.b1, c.depth + 1};
        stack[sp++] = {am, c.a1, bm, c.b1, c.depth + 1};
        continue;
      }
      f(d, omega, equirect_ ? glm::dvec2(0.5 * (c.a0 + c.a1), 0.5 * (c.b0 + c.b1))
                            : glm::dvec2((0.5 * (c.a0 + c.a1) + 1.0) * 0.5 * width_, (0.5 * (c.b0 + c.b1) + 1.0) * 0.5 * width_));
    }
  }

 private:
  // The bilinear function's taps at texel-unit coordinate p (Bilinear): the two map columns (u
  // wraps: i0 is -1 .. width - 1 for a point of the map; the remainder only past it) or rows
  // (v clamps) and the second one's weight.
  void tapU(double p, int& a, int& b, double& f) const {
    const double x = p / factor_ - 0.5, x0 = std::floor(x);
    const int i0 = int(x0);
    f = x - x0;
    a = i0 >= 0 && i0 < mapWidth_ ? i0 : (i0 == -1 ? mapWidth_ - 1 : ((i0 % mapWidth_) + mapWidth_) % mapWidth_);
    b = a + 1 < mapWidth_ ? a + 1 : 0;
  }
  void tapV(double p, int& a, int& b, double& f) const {
    const double y = p / factor_ - 0.5, y0 = std::floor(y);
    const int j0 = int(y0);
    f = y - y0;
    a = std::clamp(j0, 0, mapHeight_ - 1), b = std::clamp(j0 + 1, 0, mapHeight_ - 1);
  }
  glm::dvec3 texel(int u, int v) const {
    const float* p = &map_[3 * (size_t(v) * mapWidth_ + u)];
    return glm::dvec3(p[0], p[1], p[2]);
  }
  // A cell's centre direction, exact solid angle and half angular diagonal: equirect in texel
  // units [x0, x1] x [y0, y1]; a cube face in face coordinates [s0, s1] x [t0, t1] of [-1, 1].
  void cellEquirect(double x0, double x1, double y0, double y1, glm::dvec3& d, double& omega, double& half) const;
  void cellCube(int face, double s0, double s1, double t0, double t1, glm::dvec3& d, double& omega, double& half) const;
  bool equirect_ = false;
  int width_ = 0, height_ = 0;
  std::vector<float> map_;  // Bilinear: the map's radiance, RGB a texel, row by row; else empty
  int mapWidth_ = 0, mapHeight_ = 0, factor_ = 1;  // Bilinear: the map's size; texels a map texel a side
  double texelAngle_ = 0, halfDiagonal_ = 0;
};

// Exact integrals over a texel field (the source constant over each texel) of GGX kernels, for
// one direction. Texels are summed at their centres where the kernel is smooth across a texel;
// where it is not (near the peak, and wherever a grazing v makes h turn fast), each such texel is
// cut into m x m sub-texels sized by the kernel's local width (glossy/ggx_cells.h), summed with their
// exact solid angles. q grows with quality.
// P(r) (the prefilter: n = v = r):
glm::dvec3 ggxPrefilterExact(const TexelField& src, glm::dvec3 r, double alpha, int q = 1);
// The integral the split sum approximates, int L(l) f_GGX(v, l) (n.l) dl with Schlick's F0, and
// the irradiance E = int L (n.l)+ dl (the multiple-scattering term's light), in double.
struct FullIntegral {
  glm::dvec3 radiance, irradiance;
};
FullIntegral ggxFullIntegral(const TexelField& src, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double alpha, int q = 1);

// ggx::splitSumDfg(n.v, alpha, k) for one alpha, made once on kNodes nodes uniform in (n.v)^(1/4)
// (dense at grazing n.v, where (A, B) turn fastest at small alpha) and read by cubic Lagrange
// interpolation: within 1.1e-6 of the rule from roughness 0.02 to 1 (tests/test_split_sum.cpp;
// the rule is 1e-5 off its k = 512 value). The rule costs ~60 us a call at k = 48 (a fifth of
// the GGX reference's pixel), the table ~15 ms once.
class DfgOverNv {
 public:
  static constexpr int kNodes = 257;
  DfgOverNv(double alpha, int k);
  glm::dvec2 operator()(double nv) const;

 private:
  // The rule holds n.v at 1e-6 and above (ggx::splitSumDfg): the nodes span (1e-6)^(1/4) to 1.
  static constexpr double kMinNv = 1e-6, kS0 = 0.031622776601683794;
  std::vector<glm::dvec2> t_;
};

// The seed's Phong exponent for a GGX alpha, to compare the chains at matched roughness: Walter
// et al. 2007's Blinn-Phong exponent 2 / alpha^2 - 2 for D over the half vector, a quarter of it
// for the lobe about the reflected direction (its angles are twice the half vector's):
// e = 1 / (2 alpha^2) - 1/2. (GGX's tail is heavier than any Phong lobe's: the means of cos
// differ; tests/test_split_sum.cpp.)
double phongExponentForAlpha(double alpha);

}  // namespace shadelab::glossy
