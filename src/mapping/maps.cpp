#include "mapping/maps.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "mapping/cubemap.h"
#include "mapping/equirect.h"
#include "mapping/isocube.h"
#include "mapping/sphere2d.h"
#include "core/conventions.h"

namespace shadelab::mapping {
namespace {

bool equirectUv(glm::vec2 uv, glm::vec3& d) {
  d = mapping::equirectUvToDir(uv);
  return true;
}
double equirectSolidAngle(int, int j, int w, int h) { return mapping::equirectTexelSolidAngle(j, w, h); }
double cubeFacesSolidAngle(int i, int j, int, int h) { return mapping::cubeTexelSolidAngle(i % h, j, h); }
double isocubeSolidAngle(int, int, int, int h) { return mapping::isocubeTexelSolidAngle(0, 0, h); }
double octEqualAreaSolidAngle(int, int, int w, int h) { return 4.0 * conv::kPiD / (double(w) * h); }

}  // namespace

const std::vector<MapSpec>& allMaps() {

  static const std::vector<MapSpec> table = {
      {"equirect", "latitude-longitude", "Blinn & Newell 1976", 2, 1, true, mapping::equirectDirToUv, equirectUv,
       equirectSolidAngle, Wrap::Repeat, Wrap::ClampToEdge, "poles (texels shrink to sin theta), seam at phi = +-pi"},
      {"sinusoidal", "sinusoidal equal-area (the seed's Mercator equal area)", "Snyder 1987, Map Projections", 2, 1, true,
       sinusoidalDirToUv, sinusoidalUvToDir, sinusoidalTexelSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "edge of the valid area (shear near the poles and far meridians), seam at lambda = +-pi; 21% of texels unused"},
      {"spheremap", "sphere map / light probe (view dependent)", "OpenGL GL_SPHERE_MAP; Miller & Hoffman 1984", 1, 1, true,
       sphereMapDirToUv, sphereMapUvToDir, sphereMapTexelSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "the rim: the direction away from the viewer spreads over the whole circle"},
      {"angular", "Debevec angular light probe", "Debevec 1998", 1, 1, true, angularDirToUv, angularUvToDir, angularTexelSolidAngle,
       Wrap::ClampToEdge, Wrap::ClampToEdge, "the rim: the back direction spreads over the circle"},
      {"cube", "cube map, face list +X -X +Y -Y +Z -Z (6n x n)", "Greene 1986; OpenGL cube maps", 6, 1, true,
       mapping::cubeFacesDirToUv, mapping::cubeFacesUvToDir, cubeFacesSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "face edges and corners (texels 3 sqrt 3 smaller at corners than at centres)"},
      {"cube-cross", "cube map, horizontal cross (4n x 3n)", "Greene 1986", 4, 3, true, mapping::cubeCrossDirToUv,
       mapping::cubeCrossUvToDir, mapping::cubeCrossTexelSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge, "as cube; half the image unused"},
      {"isocube", "equal-area cube (face list, warped)", "Wan, Wong & Leung 2007 (warp: inverse CDF, Arvo 2001)", 6, 1,
       true, mapping::isocubeFacesDirToUv, mapping::isocubeFacesUvToDir, isocubeSolidAngle, Wrap::ClampToEdge,
       Wrap::ClampToEdge, "face edges (texel rows of adjacent faces do not line up on some edges)", true},
      {"paraboloid", "dual paraboloid, front | back (2n x n)", "Heidrich & Seidel 1998", 2, 1, true, paraboloidDirToUv,
       paraboloidUvToDir, paraboloidTexelSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "the rim between the halves (density 4x the centre's); corners unused (21%)"},
      {"octahedral", "octahedral (square, +Y at the centre)", "Engelhardt & Dachsbacher 2008", 1, 1, true,
       octahedralDirToUv, octahedralUvToDir, octahedralTexelSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "the folded lower half's edges and the four octant creases"},
      {"octahedral-ea", "equal-area octahedral", "Clarberg 2008", 1, 1, true, octahedralEqualAreaDirToUv,
       octahedralEqualAreaUvToDir, octEqualAreaSolidAngle, Wrap::ClampToEdge, Wrap::ClampToEdge,
       "the octant creases (shape distortion, equal area)", true},
  };
  return table;
}

const MapSpec& findMap(const std::string& name) {
  std::string known;
  for (const MapSpec& m : allMaps()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : ", ") + m.name;
  }
  throw Error("unknown map '" + name + "' (known: " + known + ")");
}

void checkSize(const MapSpec& m, int w, int h, const std::string& file) {
  if (w * m.aspectH != h * m.aspectW || w % m.aspectW != 0)
    throw Error(file + ": a " + m.name + " map must be " + std::to_string(m.aspectW) + ":" + std::to_string(m.aspectH) +
                " (" + m.summary + "), this one is " + std::to_string(w) + "x" + std::to_string(h));
}

// 8-point Gauss-Legendre on [0, 1].
static constexpr double kGx[8] = {0.0198550717512319, 0.1016667612931866, 0.2372337950418355, 0.4082826787521751,
                                  0.5917173212478249, 0.7627662049581645, 0.8983332387068134, 0.9801449282487681};
static constexpr double kGw[8] = {0.0506142681451881, 0.1111905172266872, 0.1568533229389436, 0.1813418916891810,
                                  0.1813418916891810, 0.1568533229389436, 0.1111905172266872, 0.0506142681451881};

double numericTexelSolidAngle(const MapSpec& m, int i, int j, int w, int h) {
  const double du = 1.0 / w, dv = 1.0 / h, e = 1e-4;
  double sum = 0.0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const glm::vec2 uv(float((i + kGx[a]) * du), float((j + kGx[b]) * dv));
      glm::vec3 d, dx0, dx1, dy0, dy1;
      if (!m.uvToDir(uv, d)) continue;
      const float he = float(e * du), ve = float(e * dv);
      m.uvToDir(uv + glm::vec2(he, 0), dx1);
      m.uvToDir(uv - glm::vec2(he, 0), dx0);
      m.uvToDir(uv + glm::vec2(0, ve), dy1);
      m.uvToDir(uv - glm::vec2(0, ve), dy0);
      const glm::dvec3 ju = glm::dvec3(dx1 - dx0) / (2.0 * e), jv = glm::dvec3(dy1 - dy0) / (2.0 * e);
      sum += kGw[a] * kGw[b] * glm::length(glm::cross(ju, jv));
    }
  return sum;
}

double texelSolidAngle(const MapSpec& m, int i, int j, int w, int h) {
  return m.texelSolidAngle ? m.texelSolidAngle(i, j, w, h) : numericTexelSolidAngle(m, i, j, w, h);
}

Uniformity uniformity(const MapSpec& m, int w, int h) {
  std::vector<double> sa(size_t(w) * h);
#pragma omp parallel for schedule(dynamic, 4)
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) sa[size_t(j) * w + i] = texelSolidAngle(m, i, j, w, h);
  Uniformity u{1e300, 0, 0, 0, 0};
  size_t used = 0;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double s = sa[size_t(j) * w + i];
      u.totalSolidAngle += s;
      if (s <= 1e-12 * 4 * conv::kPiD / sa.size()) continue;
      ++used;
      // Texels cut by the edge of the valid area are slivers: the ratio counts whole texels only.
      bool whole = true;
      glm::vec3 d;
      for (float a : {0.001f, 0.999f})
        for (float b : {0.001f, 0.999f}) whole = whole && m.uvToDir({(i + a) / w, (j + b) / h}, d);
      if (!whole) continue;
      u.minSolidAngle = std::min(u.minSolidAngle, s);
      u.maxSolidAngle = std::max(u.maxSolidAngle, s);
    }
  u.ratio = u.maxSolidAngle / u.minSolidAngle;
  u.usedFraction = double(used) / sa.size();
  return u;
}

Image cubeFaceList(const MapSpec& m, const Image& img) {
  if (m.name != "cube-cross") return img;
  const int n = img.width / 4;
  Image list(6 * n, n);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        glm::vec3 d = cubeFaceToDir(f, 2.0f * (x + 0.5f) / n - 1.0f, 2.0f * (y + 0.5f) / n - 1.0f);
        const glm::vec2 uv = mapping::cubeCrossDirToUv(d);
        list.at(f * n + x, y) = img.at(std::min(int(uv.x * img.width), img.width - 1), std::min(int(uv.y * img.height), img.height - 1));
      }
  return list;
}

MapImage makeMapImage(const MapSpec& m, Image img, const std::string& name) {
  checkSize(m, img.width, img.height, name);
  MapImage mi;
  mi.map = &m;
  if (m.name == "cube" || m.name == "cube-cross" || m.name == "isocube") {
    mi.cube = CubeTexture::fromFaceList(cubeFaceList(m, img), false);
    mi.isocubeWarp = m.name == "isocube";
  }
  mi.tex = Texture2D::fromImage(std::move(img), m.wrapS, m.wrapT, false);
  return mi;
}

MapImage viewMapImage(const MapSpec& m, const Texture2D& tex, const std::string& name) {
  if (m.name == "cube" || m.name == "cube-cross" || m.name == "isocube" || tex.levels.empty() || tex.wrapS != m.wrapS ||
      tex.wrapT != m.wrapT)
    throw Error(name + ": viewMapImage takes a 2D layout's texture with its wrap modes");
  checkSize(m, tex.width(), tex.height(), name);
  MapImage mi;
  mi.map = &m;
  mi.view = &tex;
  return mi;
}

glm::vec3 MapImage::lookup(glm::vec3 dir) const {
  if (cube) return cube->bilinear(0, isocubeWarp ? mapping::isocubeWarpDir(dir) : dir);
  return texture().bilinear(0, map->dirToUv(dir));
}

namespace {

// cubeFacesUvToDir's face and face coordinate along one atlas axis, the same float operations.
struct FaceS {
  int face;
  float s;
};
FaceS cubeFacesColumn(float u) {
  const float x = std::clamp(u, 0.0f, 1.0f) * 6.0f;
  const int face = std::min(int(x), 5);
  return {face, 2.0f * (x - face) - 1.0f};
}
float cubeFacesRow(float v) { return 2.0f * std::clamp(v, 0.0f, 1.0f) - 1.0f; }

// An equirect map's level 0 as its texture samples it (u repeats, v clamps), inlined: a sample's
// lookup is most of resample's time.
struct EquirectLookup {
  const Image& l;
  glm::mat3 frame;
  glm::vec3 operator()(glm::vec3 dir) const { return bilinearAt(l, equirectDirToUv(frame * dir), Wrap::Repeat, Wrap::ClampToEdge); }
};
struct MapLookup {
  const MapImage& src;
  glm::mat3 frame;
  glm::vec3 operator()(glm::vec3 dir) const { return src.lookup(frame * dir); }
};

// cubeFaceToDir's (x, y, z) for face F as the (1, sc, tc) component each takes and its sign.
template <int F>
struct FaceAxes;
template <> struct FaceAxes<0> { static constexpr int src[3] = {0, 2, 1}; static constexpr bool neg[3] = {false, true, true}; };
template <> struct FaceAxes<1> { static constexpr int src[3] = {0, 2, 1}; static constexpr bool neg[3] = {true, true, false}; };
template <> struct FaceAxes<2> { static constexpr int src[3] = {1, 0, 2}; static constexpr bool neg[3] = {false, false, false}; };
template <> struct FaceAxes<3> { static constexpr int src[3] = {1, 0, 2}; static constexpr bool neg[3] = {false, true, true}; };
template <> struct FaceAxes<4> { static constexpr int src[3] = {1, 2, 0}; static constexpr bool neg[3] = {false, true, false}; };
template <> struct FaceAxes<5> { static constexpr int src[3] = {1, 2, 0}; static constexpr bool neg[3] = {true, true, true}; };

#if defined(__SSE2__)
struct V4 {
  __m128 x, y, z;
};
// glm::normalize(cubeFaceToDir(F, sc, tc)) on four lanes: the same IEEE operations in the same order.
template <int F>
inline V4 faceDir4(__m128 sc, __m128 tc) {
  const __m128 in[3] = {_mm_set1_ps(1.0f), sc, tc};
  const __m128 sign = _mm_set1_ps(-0.0f);
  __m128 v[3];
  for (int q = 0; q < 3; ++q) v[q] = FaceAxes<F>::neg[q] ? _mm_xor_ps(in[FaceAxes<F>::src[q]], sign) : in[FaceAxes<F>::src[q]];
  const __m128 dot = _mm_add_ps(_mm_add_ps(_mm_mul_ps(v[0], v[0]), _mm_mul_ps(v[1], v[1])), _mm_mul_ps(v[2], v[2]));
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(dot));
  return {_mm_mul_ps(v[0], inv), _mm_mul_ps(v[1], inv), _mm_mul_ps(v[2], inv)};
}
// glm::length(glm::cross(a, b)) in double, two lanes.
inline __m128d crossLength2(__m128d ax, __m128d ay, __m128d az, __m128d bx, __m128d by, __m128d bz) {
  const __m128d cx = _mm_sub_pd(_mm_mul_pd(ay, bz), _mm_mul_pd(by, az));
  const __m128d cy = _mm_sub_pd(_mm_mul_pd(az, bx), _mm_mul_pd(bz, ax));
  const __m128d cz = _mm_sub_pd(_mm_mul_pd(ax, by), _mm_mul_pd(bx, ay));
  return _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(cx, cx), _mm_mul_pd(cy, cy)), _mm_mul_pd(cz, cz)));
}
#endif

// One row of samples on face F: each sample's direction and its solid-angle weight (the map's
// Jacobian by central differences, as resample's generic loop), four samples at a time (SSE2,
// which every x86-64 has, and no FMA: the texels stay those of the scalar loop to the bit).
template <int F>
void rowWeights(const float* s, const float* slo, const float* shi, float t, float tlo, float thi, int count, float* dx,
                float* dy, float* dz, double* wt) {
  int c = 0;
#if defined(__SSE2__)  // every x86-64; elsewhere (the browser's wasm) the scalar loop below does it all
  const __m128 t4 = _mm_set1_ps(t), tlo4 = _mm_set1_ps(tlo), thi4 = _mm_set1_ps(thi);
  for (; c + 4 <= count; c += 4) {
    const __m128 s4 = _mm_loadu_ps(s + c);
    const V4 d = faceDir4<F>(s4, t4);
    const V4 x0 = faceDir4<F>(_mm_loadu_ps(slo + c), t4), x1 = faceDir4<F>(_mm_loadu_ps(shi + c), t4);
    const V4 y0 = faceDir4<F>(s4, tlo4), y1 = faceDir4<F>(s4, thi4);
    _mm_storeu_ps(dx + c, d.x), _mm_storeu_ps(dy + c, d.y), _mm_storeu_ps(dz + c, d.z);
    const __m128 ax = _mm_sub_ps(x1.x, x0.x), ay = _mm_sub_ps(x1.y, x0.y), az = _mm_sub_ps(x1.z, x0.z);
    const __m128 bx = _mm_sub_ps(y1.x, y0.x), by = _mm_sub_ps(y1.y, y0.y), bz = _mm_sub_ps(y1.z, y0.z);
    const auto hi = [](__m128 v) { return _mm_cvtps_pd(_mm_movehl_ps(v, v)); };
    _mm_storeu_pd(wt + c, crossLength2(_mm_cvtps_pd(ax), _mm_cvtps_pd(ay), _mm_cvtps_pd(az), _mm_cvtps_pd(bx), _mm_cvtps_pd(by), _mm_cvtps_pd(bz)));
    _mm_storeu_pd(wt + c + 2, crossLength2(hi(ax), hi(ay), hi(az), hi(bx), hi(by), hi(bz)));
  }
#endif
  for (; c < count; ++c) {
    const glm::vec3 d = glm::normalize(cubeFaceToDir(F, s[c], t));
    const glm::vec3 x0 = glm::normalize(cubeFaceToDir(F, slo[c], t));
    const glm::vec3 x1 = glm::normalize(cubeFaceToDir(F, shi[c], t));
    const glm::vec3 y0 = glm::normalize(cubeFaceToDir(F, s[c], tlo));
    const glm::vec3 y1 = glm::normalize(cubeFaceToDir(F, s[c], thi));
    dx[c] = d.x, dy[c] = d.y, dz[c] = d.z;
    wt[c] = glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0)));
  }
}

// resample's supersampled loop for the cube face list, the same texels to the bit: the atlas
// coordinates of every sample column and row (and of the Jacobian's central differences) are
// made once rather than per sample, and a row of samples is filtered into a row of texels.
template <class Lookup>
void resampleCubeFaces(const Lookup& lookup, int w, int h, int k, Image& out) {
  const float e = 0.25f / (k * float(std::max(w, h)));
  struct Column {
    FaceS c, lo, hi;  // the sample, and the sample -/+ e along u
  };
  struct Row {
    float c, lo, hi;
  };
  std::vector<Column> cols(size_t(w) * k);
  std::vector<Row> rows(size_t(h) * k);
  for (int i = 0; i < w; ++i)
    for (int a = 0; a < k; ++a) {
      const float u = float((i + (a + 0.5) / k) / w);
      cols[size_t(i) * k + a] = {cubeFacesColumn(u), cubeFacesColumn(u - e), cubeFacesColumn(u + e)};
    }
  for (int j = 0; j < h; ++j)
    for (int b = 0; b < k; ++b) {
      const float v = float((j + (b + 0.5) / k) / h);
      rows[size_t(j) * k + b] = {cubeFacesRow(v), cubeFacesRow(v - e), cubeFacesRow(v + e)};
    }
  // Struct of arrays per sample column for rowWeights.
  std::vector<float> sc(cols.size()), slo(cols.size()), shi(cols.size());
  for (size_t c = 0; c < cols.size(); ++c) sc[c] = cols[c].c.s, slo[c] = cols[c].lo.s, shi[c] = cols[c].hi.s;
  const int perFace = int(cols.size()) / 6;
  using Kernel = void (*)(const float*, const float*, const float*, float, float, float, int, float*, float*, float*, double*);
  static constexpr Kernel kernels[6] = {rowWeights<0>, rowWeights<1>, rowWeights<2>, rowWeights<3>, rowWeights<4>, rowWeights<5>};
#pragma omp parallel
  {
    std::vector<glm::dvec3> sum(static_cast<size_t>(w));
    std::vector<double> wsum(static_cast<size_t>(w)), wt(cols.size());
    std::vector<float> dx(cols.size()), dy(cols.size()), dz(cols.size());
#pragma omp for schedule(dynamic, 2)
    for (int j = 0; j < h; ++j) {
      std::fill(sum.begin(), sum.end(), glm::dvec3(0.0));
      std::fill(wsum.begin(), wsum.end(), 0.0);
      for (int b = 0; b < k; ++b) {
        const Row& r = rows[size_t(j) * k + b];
        for (int f = 0; f < 6; ++f) {
          const size_t o = size_t(f) * perFace;
          kernels[f](&sc[o], &slo[o], &shi[o], r.c, r.lo, r.hi, perFace, &dx[o], &dy[o], &dz[o], &wt[o]);
        }
        // A face's first and last columns take a difference across the face edge.
        for (size_t c = 0; c < cols.size(); ++c) {
          const Column& cc = cols[c];
          if (cc.lo.face == cc.c.face && cc.hi.face == cc.c.face) continue;
          const glm::vec3 x0 = glm::normalize(cubeFaceToDir(cc.lo.face, cc.lo.s, r.c));
          const glm::vec3 x1 = glm::normalize(cubeFaceToDir(cc.hi.face, cc.hi.s, r.c));
          const glm::vec3 y0 = glm::normalize(cubeFaceToDir(cc.c.face, cc.c.s, r.lo));
          const glm::vec3 y1 = glm::normalize(cubeFaceToDir(cc.c.face, cc.c.s, r.hi));
          wt[c] = glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0)));
        }
        for (int i = 0; i < w; ++i)
          for (int a = 0; a < k; ++a) {
            const size_t c = size_t(i) * k + a;
            sum[size_t(i)] += glm::dvec3(lookup(glm::vec3(dx[c], dy[c], dz[c]))) * wt[c];
            wsum[size_t(i)] += wt[c];
          }
      }
      for (int i = 0; i < w; ++i) out.at(i, j) = glm::vec3(sum[size_t(i)] / wsum[size_t(i)]);
    }
  }
}

}  // namespace

Image resample(const MapImage& src, const MapSpec& to, int w, int h, const glm::mat3& frame) {
  checkSize(to, w, h, "convert output");
  // Samples per texel side: enough that each source texel is visited about twice. Where a target
  // texel is at most half a source texel across (magnification), one bilinear sample at its centre
  // is that mean to second order, and needs no Jacobian: 20x less work for the large map sizes.
  // An equal-area map needs none either: its samples are averaged (a fifth of the direction work).
  const double srcTexel = 4.0 * conv::kPiD / (double(src.texture().width()) * src.texture().height());
  const double dstTexel = 4.0 * conv::kPiD / (double(w) * h);
  const double perSide = 2.0 * std::sqrt(dstTexel / srcTexel);
  const int k = perSide <= 1.0 ? 1 : std::clamp(int(std::ceil(perSide)), 2, 32);
  Image out(w, h);
  if (k > 1 && to.uvToDir == mapping::cubeFacesUvToDir) {
    const Texture2D& t = src.texture();
    if (!src.cube && src.map->dirToUv == mapping::equirectDirToUv && t.wrapS == Wrap::Repeat && t.wrapT == Wrap::ClampToEdge)
      resampleCubeFaces(EquirectLookup{t.levels[0], frame}, w, h, k, out);
    else
      resampleCubeFaces(MapLookup{src, frame}, w, h, k, out);
    return out;
  }
#pragma omp parallel for schedule(dynamic, 2)
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      glm::dvec3 sum(0.0);
      double wsum = 0.0;
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          const glm::vec2 uv(float((i + (a + 0.5) / k) / w), float((j + (b + 0.5) / k) / h));
          glm::vec3 d;
          const bool valid = to.uvToDir(uv, d);
          if (!valid) continue;
          if (k == 1) {
            sum = glm::dvec3(src.lookup(frame * d));
            wsum = 1.0;
            continue;
          }
          if (to.equalArea) {  // every sample's solid angle is the same: the mean is the plain one
            sum += glm::dvec3(src.lookup(frame * d));
            wsum += 1.0;
            continue;
          }
          // Solid-angle weight of this sample: the map's Jacobian, by central differences.
          const float e = 0.25f / (k * float(std::max(w, h)));
          glm::vec3 x0, x1, y0, y1;
          to.uvToDir(uv - glm::vec2(e, 0), x0);
          to.uvToDir(uv + glm::vec2(e, 0), x1);
          to.uvToDir(uv - glm::vec2(0, e), y0);
          to.uvToDir(uv + glm::vec2(0, e), y1);
          const double wt = glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0)));
          sum += glm::dvec3(src.lookup(frame * d)) * wt;
          wsum += wt;
        }
      if (wsum > 0.0) {
        out.at(i, j) = glm::vec3(sum / wsum);
      } else {
        glm::vec3 d;
        to.uvToDir({(i + 0.5f) / w, (j + 0.5f) / h}, d);  // gutter: nearest valid direction
        out.at(i, j) = src.lookup(frame * d);
      }
    }
  return out;
}

}  // namespace shadelab::mapping
