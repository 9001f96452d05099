#include "glossy/split_sum.h"

#include <algorithm>
#include <cmath>

#include "brdf/ggx_microfacet.h"
#include "core/conventions.h"
#include "core/error.h"
#include "glossy/ggx_cells.h"
#include "mapping/cubemap.h"
#include "mapping/equirect.h"

namespace shadelab::glossy {

float lodForRoughness(float roughness, RoughnessMip m, float maxLevel) {
  const float r = std::clamp(roughness, 0.0f, 1.0f);
  return maxLevel * (m == RoughnessMip::Linear ? r : r * (2.0f - r));
}

double roughnessForLevel(int k, RoughnessMip m, int levels) {
  const double x = std::clamp(double(k) / (levels - 1), 0.0, 1.0);
  return m == RoughnessMip::Linear ? x : 1.0 - std::sqrt(1.0 - x);
}

void checkSpec(const GgxChainSpec& s) {
  if (s.size < 2 || (s.size & (s.size - 1)))
    throw Error("GGX chain: the base size " + std::to_string(s.size) + " is not a power of two");
  if (s.levels < 2 || s.levels > 31 || (s.size >> (s.levels - 1)) < 1)
    throw Error("GGX chain: " + std::to_string(s.levels) + " levels do not fit a face of " + std::to_string(s.size) +
                " texels (at most log2(size) + 1)");
  if (s.samples < 1) throw Error("GGX chain: samples must be >= 1");
}

namespace {
// An orthonormal frame about z (Frisvad 2012, revised by Duff et al. 2017).
void frame(glm::dvec3 z, glm::dvec3& x, glm::dvec3& y) {
  const double sign = std::copysign(1.0, z.z), a = -1.0 / (sign + z.z), b = z.x * z.y * a;
  x = {1.0 + sign * z.x * z.x * a, sign * b, -sign * z.x};
  y = {b, sign + z.y * z.y * a, -z.y};
}

double radicalInverse2(unsigned i) {
  i = (i << 16u) | (i >> 16u);
  i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
  i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
  i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
  i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
  return double(i) * 2.3283064365386963e-10;
}
}  // namespace

// Krivanek & Colbert 2008, "Real-time Shading with Filtered Importance Sampling": each sample reads
// the source at the level whose texel solid angle matches the sample's share of the lobe,
// lod = 0.5 log2(K Omega_s / Omega_p), Omega_s = 1 / (N pdf), Omega_p = 4 pi / (6 w^2), K = 4 (cmgen).
glm::dvec3 ggxPrefilterSampled(const CubeTexture& box, glm::dvec3 r, double alpha, int samples) {
  glm::dvec3 tx, ty;
  frame(r, tx, ty);
  const double w = box.size(), omegaP = 4.0 * conv::kPiD / (6.0 * w * w);
  glm::dvec3 sum(0.0);
  double wsum = 0.0;
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 hl = ggx::sampleHalfVector((i + 0.5) / samples, radicalInverse2(unsigned(i)), alpha);
    const glm::dvec3 h = hl.x * tx + hl.y * ty + hl.z * r;
    const double rh = hl.z;
    const glm::dvec3 l = 2.0 * rh * h - r;
    const double rl = glm::dot(r, l);
    if (!(rl > 0.0)) continue;
    const double pdf = ggx::ggxD(rh, alpha) / 4.0;  // D (n.h) / (4 v.h) with n = v
    const double omegaS = 1.0 / (samples * pdf);
    const double lod = std::max(0.5 * std::log2(4.0 * omegaS / omegaP), 0.0);
    sum += rl * glm::dvec3(box.sampleLod(glm::vec3(l), float(lod)));
    wsum += rl;
  }
  return wsum > 0.0 ? sum / wsum : glm::dvec3(0.0);
}

CubeTexture prefilterGgx(const CubeTexture& box, const GgxChainSpec& s) {
  checkSpec(s);
  if (box.size() != s.size) throw Error("GGX chain: the source cube is not of the chain's base size");
  std::vector<std::vector<Image>> levels(s.levels);
  for (int f = 0; f < 6; ++f) levels[0].push_back(box.faces[f].levels[0]);
  const TexelField field = s.method == GgxPrefilter::Exact ? TexelField::cube(box, 0) : TexelField();
  for (int k = 1; k < s.levels; ++k) {
    const int n = s.size >> k;
    const double alpha = ggx::alphaFromRoughness(roughnessForLevel(k, s.mip, s.levels));
    if (s.method == GgxPrefilter::Blocks) {
      levels[k] = prefilterGgxLobe(box, alpha, n);
      continue;
    }
    levels[k].assign(6, Image(n, n));
#pragma omp parallel for collapse(2) schedule(dynamic, 1)
    for (int f = 0; f < 6; ++f)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const glm::dvec3 r = texelDir(f, i, j, n);
          levels[k][f].at(i, j) = glm::vec3(s.method == GgxPrefilter::Exact ? ggxPrefilterExact(field, r, alpha)
                                                                             : ggxPrefilterSampled(box, r, alpha, s.samples));
        }
  }
  return fromLevels(std::move(levels));
}

namespace {
// The weights of a row's (or column's) n samples in the mean over [a, b] (texel units) of their
// linear interpolation between sample centres j + 0.5 (u wrapped; v clamped past the end
// centres), weighted by 1 (u) or by sin(pi u / n) (v: solid angle).
std::vector<std::pair<int, double>> meanWeights(double a, double b, int n, bool wrap) {
  const double kappa = conv::kPiD / n;
  auto i0 = [&](double p, double q) { return wrap ? q - p : (std::cos(kappa * p) - std::cos(kappa * q)) / kappa; };
  auto i1 = [&](double p, double q) {  // int u w(u) du
    if (wrap) return 0.5 * (q * q - p * p);
    auto f = [&](double u) { return (std::sin(kappa * u) - kappa * u * std::cos(kappa * u)) / (kappa * kappa); };
    return f(q) - f(p);
  };
  std::vector<std::pair<int, double>> w;
  auto add = [&](int j, double x) {
    j = wrap ? ((j % n) + n) % n : std::clamp(j, 0, n - 1);
    for (auto& e : w)
      if (e.first == j) return void(e.second += x);
    w.push_back({j, x});
  };
  double total = 0.0;
  for (double p = a; p < b;) {
    const int j = int(std::floor(p - 0.5));  // the piece between centres j + 0.5 and j + 1.5
    const double q = std::min(b, j + 1.5), c0 = j + 0.5;
    const double w0 = i0(p, q), w1 = i1(p, q) - c0 * w0;  // int w, int w (u - c0)
    add(j, w0 - w1), add(j + 1, w1);
    total += w0;
    p = q;
  }
  for (auto& e : w) e.second /= total;
  return w;
}
}  // namespace

TexelField TexelField::equirect(const Image& map, Reconstruction rec, int factor) {
  if (rec == Reconstruction::TexelConstant && factor != 1) throw Error("TexelField: a texel-constant source has no finer grid");
  if (factor < 1) throw Error("TexelField: the grid factor must be >= 1");
  TexelField t;
  const bool bilinear = rec == Reconstruction::Bilinear;
  const int w = map.width * factor, h = map.height * factor;
  const size_t n = size_t(w) * h;
  for (auto* v : {&t.dx, &t.dy, &t.dz, &t.lr, &t.lg, &t.lb, &t.omega}) v->resize(n);
  // Bilinear: each texel of the factor x finer grid holds the mean of the map's bilinear function
  // over it (a product of a row's and a column's weights: 1/8, 3/4, 1/8 a side at factor 1).
  std::vector<std::vector<std::pair<int, double>>> cols(bilinear ? w : 0), rows(bilinear ? h : 0);
  for (int x = 0; x < int(cols.size()); ++x) cols[x] = meanWeights(double(x) / factor, double(x + 1) / factor, map.width, true);
  for (int y = 0; y < int(rows.size()); ++y) rows[y] = meanWeights(double(y) / factor, double(y + 1) / factor, map.height, false);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < h; ++y) {
    const double omega = mapping::equirectTexelSolidAngle(y, w, h);
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * w + x;
      // equirect.h: u = 0.5 + atan2(x, -z) / 2pi, v = theta / pi from +Y (in double).
      const double phi = ((x + 0.5) / w - 0.5) * 2.0 * conv::kPiD, theta = (y + 0.5) / h * conv::kPiD;
      t.dx[i] = float(std::sin(theta) * std::sin(phi)), t.dy[i] = float(std::cos(theta)), t.dz[i] = float(-std::sin(theta) * std::cos(phi));
      glm::dvec3 l(0.0);
      if (bilinear) {
        for (const auto& [r, wr] : rows[y])
          for (const auto& [c, wc] : cols[x]) l += wr * wc * glm::dvec3(map.at(c, r));
      } else {
        l = glm::dvec3(map.at(x, y));
      }
      t.lr[i] = float(l.x * omega), t.lg[i] = float(l.y * omega), t.lb[i] = float(l.z * omega), t.omega[i] = float(omega);
    }
  }
  if (bilinear) {
    t.map_.resize(3 * size_t(map.width) * map.height);
    for (size_t i = 0; i < map.pixels.size(); ++i) {
      const glm::vec3& c = map.pixels[i];
      t.map_[3 * i] = c.x, t.map_[3 * i + 1] = c.y, t.map_[3 * i + 2] = c.z;
    }
    t.mapWidth_ = map.width, t.mapHeight_ = map.height, t.factor_ = factor;
  }
  t.equirect_ = true;
  t.texelAngle_ = conv::kPiD / h;
  t.halfDiagonal_ = 0.5 * std::hypot(conv::kPiD / h, 2.0 * conv::kPiD / w);  // at the equator
  t.width_ = w, t.height_ = h;
  return t;
}

TexelField TexelField::cube(const CubeTexture& c, int level) {
  TexelField t;
  const int n = c.faces[0].levels[level].width;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = texelDir(f, i, j, n);
        const double omega = mapping::cubeTexelSolidAngle(i, j, n);
        const glm::vec3 l = c.faces[f].levels[level].at(i, j);
        t.dx.push_back(float(d.x)), t.dy.push_back(float(d.y)), t.dz.push_back(float(d.z));
        t.lr.push_back(float(l.x * omega)), t.lg.push_back(float(l.y * omega)), t.lb.push_back(float(l.z * omega));
        t.omega.push_back(float(omega));
      }
  t.width_ = t.height_ = n;
  t.texelAngle_ = 2.0 / n;  // a face-centre texel
  t.halfDiagonal_ = 0.5 * std::sqrt(2.0) * t.texelAngle_;
  return t;
}

void TexelField::cellEquirect(double x0, double x1, double y0, double y1, glm::dvec3& d, double& omega, double& half) const {
  const double dPhi = (x1 - x0) / width_ * 2.0 * conv::kPiD, t0 = y0 / height_ * conv::kPiD, t1 = y1 / height_ * conv::kPiD;
  const double phi = (0.5 * (x0 + x1) / width_ - 0.5) * 2.0 * conv::kPiD, theta = 0.5 * (t0 + t1);
  d = {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
  omega = (std::cos(t0) - std::cos(t1)) * dPhi;
  const double widest = (t0 <= 0.5 * conv::kPiD && t1 >= 0.5 * conv::kPiD) ? 1.0 : std::max(std::sin(t0), std::sin(t1));
  half = 0.5 * std::hypot(dPhi * widest, t1 - t0);
}

void TexelField::cellCube(int face, double s0, double s1, double t0, double t1, glm::dvec3& d, double& omega, double& half) const {
  d = glm::normalize(cubeFaceToDir(face, 0.5 * (s0 + s1), 0.5 * (t0 + t1)));
  omega = mapping::cubeRectSolidAngle(s0, s1, t0, t1);
  auto angle = [&](double sa, double ta, double sb, double tb) {
    const double chord = glm::length(glm::normalize(cubeFaceToDir(face, sa, ta)) - glm::normalize(cubeFaceToDir(face, sb, tb)));
    return 2.0 * std::asin(std::min(1.0, 0.5 * chord));
  };
  half = 0.5 * std::max(angle(s0, t0, s1, t1), angle(s0, t1, s1, t0));
}

glm::dvec3 ggxPrefilterExact(const TexelField& src, glm::dvec3 r, double alpha, int q) {
  const double a2 = alpha * alpha;
  const Peak peak = peakOf(src, alpha, q);
  const float fa2m1 = float(a2 - 1.0);
  const float rx = float(r.x), ry = float(r.y), rz = float(r.z);
  // Kernel D(h) (r.l): with h = (r + l)/|r + l|, (r.h)^2 = (1 + r.l) / 2; D = a^2 / (pi t^2).
  double sr = 0, sg = 0, sb = 0, sw = 0;
  std::vector<size_t> fine;
  const size_t n = src.size();
  constexpr size_t kBlock = 4096;
  for (size_t b0 = 0; b0 < n; b0 += kBlock) {
    float br = 0, bg = 0, bb = 0, bw = 0;
    const size_t b1 = std::min(n, b0 + kBlock);
    for (size_t i = b0; i < b1; ++i) {
      const float c = rx * src.dx[i] + ry * src.dy[i] + rz * src.dz[i];
      const float nh2 = 0.5f * (1.0f + c);
      // With v = n = r: sin^2 theta |r + l|^2 = 1 - c^2, |r + l|^2 = 2 + 2c.
      if ((c > 0.0f && peak.fine(1.0f - c * c, 2.0f + 2.0f * c)) || peak.straddles(c)) {
        fine.push_back(i);
        continue;
      }
      const float t = nh2 * fa2m1 + 1.0f;
      const float w = c > 0.0f ? c / (t * t) : 0.0f;
      br += w * src.lr[i], bg += w * src.lg[i], bb += w * src.lb[i];
      bw += w * src.omega[i];
    }
    sr += br, sg += bg, sb += bb, sw += bw;
  }
  glm::dvec3 sum(sr, sg, sb);
  double norm = sw;
  for (size_t i : fine) {
    double w = 0.0;
    auto add = [&](glm::dvec3 l, double omega, glm::dvec2) {
      const double c = glm::dot(r, l);
      if (!(c > 0.0)) return;
      const double t = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0;
      w += omega * c / (t * t);
    };
    const double c0 = glm::dot(r, glm::dvec3(src.dx[i], src.dy[i], src.dz[i]));
    const int m = peak.straddles(float(c0)) ? 0 : peak.grid(std::sqrt(std::max(0.0, 0.5 * (1.0 + c0))), std::sqrt(std::max(0.0, 2.0 + 2.0 * c0)));
    if (m > 0) src.subdivide(i, m, add);
    else src.refine(i, [&](glm::dvec3 l, double half) {
      const double c = glm::dot(r, l);
      return peak.split(c, std::sqrt(std::max(0.0, 0.5 * (1.0 + c))), std::sqrt(std::max(0.0, 2.0 + 2.0 * c)), half);
    }, add);
    sum += w * glm::dvec3(src.lr[i], src.lg[i], src.lb[i]) / double(src.omega[i]);
    norm += w;
  }
  // Normalised by the same rule's integral of the kernel, so that a constant source returns itself.
  return norm > 0.0 ? sum / norm : glm::dvec3(0.0);
}

FullIntegral ggxFullIntegral(const TexelField& src, glm::dvec3 n, glm::dvec3 v, glm::dvec3 f0, double alpha, int q) {
  const double a2 = alpha * alpha;
  const Peak peak = peakOf(src, alpha, q);
  const double nv = glm::dot(n, v);
  FullIntegral out{glm::dvec3(0.0), glm::dvec3(0.0)};
  if (!(nv > 0.0)) return out;
  const float nx = float(n.x), ny = float(n.y), nz = float(n.z), vx = float(v.x), vy = float(v.y), vz = float(v.z);
  const float fnv = float(nv), fa2 = float(a2), fa2m1 = float(a2 - 1.0);
  const float vis0 = fnv * fnv * (1.0f - fa2) + fa2;
  // S1 = sum D V (n.l) L omega, S5 = the same times (1 - v.h)^5: radiance = F0 S1 + (1 - F0) S5.
  glm::dvec3 s1(0.0), s5(0.0), e(0.0);
  std::vector<size_t> fine;
  const size_t count = src.size();
  constexpr size_t kBlock = 4096;
  for (size_t b0 = 0; b0 < count; b0 += kBlock) {
    float a1r = 0, a1g = 0, a1b = 0, a5r = 0, a5g = 0, a5b = 0, er = 0, eg = 0, eb = 0;
    const size_t b1 = std::min(count, b0 + kBlock);
    for (size_t i = b0; i < b1; ++i) {
      const float nl = nx * src.dx[i] + ny * src.dy[i] + nz * src.dz[i];
      const float vl = vx * src.dx[i] + vy * src.dy[i] + vz * src.dz[i];
      const float len2 = 2.0f + 2.0f * vl;
      const float inv = len2 > 1e-12f ? 1.0f / std::sqrt(len2) : 0.0f;
      const float nh = (fnv + nl) * inv, vh = (1.0f + vl) * inv;
      if ((nh > 0.0f && peak.fine((1.0f - std::min(nh * nh, 1.0f)) * len2, len2)) || peak.straddles(nl)) {  // cut below
        fine.push_back(i);
        continue;
      }
      if (!(nl > 0.0f)) continue;
      er += nl * src.lr[i], eg += nl * src.lg[i], eb += nl * src.lb[i];
      if (!(len2 > 1e-12f) || !(vh > 0.0f)) continue;
      const float t = nh * nh * fa2m1 + 1.0f;
      const float d = fa2 / (conv::kPi * t * t);
      const float vis = 0.5f / (nl * std::sqrt(vis0) + fnv * std::sqrt(nl * nl * (1.0f - fa2) + fa2));
      const float w = d * vis * nl;
      const float x = 1.0f - vh, x2 = x * x, fc = x2 * x2 * x;
      a1r += w * src.lr[i], a1g += w * src.lg[i], a1b += w * src.lb[i];
      a5r += w * fc * src.lr[i], a5g += w * fc * src.lg[i], a5b += w * fc * src.lb[i];
    }
    s1 += glm::dvec3(a1r, a1g, a1b), s5 += glm::dvec3(a5r, a5g, a5b), e += glm::dvec3(er, eg, eb);
  }
  glm::dvec3 radiance = f0 * s1 + (glm::dvec3(1.0) - f0) * s5;
  for (size_t i : fine) addCutTexel(src, peak, n, v, f0, alpha, i, radiance, e);
  out.radiance = radiance;
  out.irradiance = e;
  return out;
}

DfgOverNv::DfgOverNv(double alpha, int k) : t_(kNodes) {
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < kNodes; ++i) {
    const double s = kS0 + (1.0 - kS0) * double(i) / (kNodes - 1), s2 = s * s;
    t_[i] = ggx::splitSumDfg(s2 * s2, alpha, k);
  }
}

glm::dvec2 DfgOverNv::operator()(double nv) const {
  const double x = (std::sqrt(std::sqrt(std::clamp(nv, kMinNv, 1.0))) - kS0) / (1.0 - kS0) * (kNodes - 1);
  const int i = std::clamp(int(std::floor(x)) - 1, 0, kNodes - 4);
  const double u = x - i;  // on nodes i .. i + 3 at u = 0 .. 3
  const double l0 = -(u - 1.0) * (u - 2.0) * (u - 3.0) / 6.0, l1 = u * (u - 2.0) * (u - 3.0) / 2.0,
               l2 = -u * (u - 1.0) * (u - 3.0) / 2.0, l3 = u * (u - 1.0) * (u - 2.0) / 6.0;
  return l0 * t_[i] + l1 * t_[i + 1] + l2 * t_[i + 2] + l3 * t_[i + 3];
}

double phongExponentForAlpha(double alpha) { return 0.5 / (alpha * alpha) - 0.5; }

}  // namespace shadelab::glossy
