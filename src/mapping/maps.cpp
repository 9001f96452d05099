#include "mapping/maps.h"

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
// cubeFaceToDir, here so that it inlines.
glm::vec3 faceDir(int face, float sc, float tc) {
  switch (face) {
    case 0: return {1.0f, -tc, -sc};
    case 1: return {-1.0f, -tc, sc};
    case 2: return {sc, 1.0f, tc};
    case 3: return {sc, -1.0f, -tc};
    case 4: return {sc, -tc, 1.0f};
    default: return {-sc, -tc, -1.0f};
  }
}

// Texture2D::bilinear's level 0 for an equirect map (u repeats, v clamps) after equirectDirToUv,
// the same float operations, here so that they inline: a sample's lookup is most of resample's time.
struct EquirectLookup {
  const Image& l;
  glm::mat3 frame;
  static void taps(float u, int n, bool repeat, int& i0, int& i1, float& frac) {
    if (!std::isfinite(u)) u = 0.0f;
    if (repeat) u -= std::floor(u);
    const float f = std::clamp(u * n - 0.5f, -1.0f, float(n)), fl = std::floor(f);
    frac = f - fl;
    i0 = int(fl);
    i1 = i0 + 1;
    if (repeat) {
      if (i0 < 0) i0 += n;
      if (i1 >= n) i1 -= n;
    } else {
      i0 = std::clamp(i0, 0, n - 1);
      i1 = std::clamp(i1, 0, n - 1);
    }
  }
  glm::vec3 operator()(glm::vec3 dir) const {
    const glm::vec3 d = frame * dir;
    const float theta = std::atan2(std::sqrt(d.x * d.x + d.z * d.z), d.y);
    const float phi = std::atan2(d.x, -d.z);
    const glm::vec2 uv(0.5f + phi / (2.0f * conv::kPi), theta / conv::kPi);
    int i0, i1, j0, j1;
    float a, b;
    taps(uv.x, l.width, true, i0, i1, a);
    taps(uv.y, l.height, false, j0, j1, b);
    const glm::vec3* r0 = &l.pixels[size_t(j0) * l.width];
    const glm::vec3* r1 = &l.pixels[size_t(j1) * l.width];
    return (1 - b) * ((1 - a) * r0[i0] + a * r0[i1]) + b * ((1 - a) * r1[i0] + a * r1[i1]);
  }
};
struct MapLookup {
  const MapImage& src;
  glm::mat3 frame;
  glm::vec3 operator()(glm::vec3 dir) const { return src.lookup(frame * dir); }
};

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
#pragma omp parallel
  {
    std::vector<glm::dvec3> sum(static_cast<size_t>(w));
    std::vector<double> wsum(static_cast<size_t>(w));
#pragma omp for schedule(dynamic, 2)
    for (int j = 0; j < h; ++j) {
      std::fill(sum.begin(), sum.end(), glm::dvec3(0.0));
      std::fill(wsum.begin(), wsum.end(), 0.0);
      for (int b = 0; b < k; ++b) {
        const Row& r = rows[size_t(j) * k + b];
        for (int i = 0; i < w; ++i)
          for (int a = 0; a < k; ++a) {
            const Column& c = cols[size_t(i) * k + a];
            const glm::vec3 d = glm::normalize(faceDir(c.c.face, c.c.s, r.c));
            const glm::vec3 x0 = glm::normalize(faceDir(c.lo.face, c.lo.s, r.c));
            const glm::vec3 x1 = glm::normalize(faceDir(c.hi.face, c.hi.s, r.c));
            const glm::vec3 y0 = glm::normalize(faceDir(c.c.face, c.c.s, r.lo));
            const glm::vec3 y1 = glm::normalize(faceDir(c.c.face, c.c.s, r.hi));
            const double wt = glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0)));
            sum[size_t(i)] += glm::dvec3(lookup(d)) * wt;
            wsum[size_t(i)] += wt;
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
