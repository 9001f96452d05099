#include "irradiance/ground_truth.h"

#include <algorithm>
#include <cmath>

#include "mapping/equirect.h"
#include "core/conventions.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/ringing_window.h"

namespace shadelab::irradiance {

GroundTruth::GroundTruth(const Environment& env)
    : GroundTruth(env.map.levels[0], glm::transpose(env.envFromWorld)) {}

GroundTruth::GroundTruth(const Image& img, const glm::mat3& worldFromMap) : w_(img.width), h_(img.height) {
  const size_t n = size_t(w_) * h_;
  for (auto* v : {&x_, &y_, &z_, &r_, &g_, &b_}) v->resize(n);
  for (int j = 0; j < h_; ++j) {
    const double dw = mapping::equirectTexelSolidAngle(j, w_, h_);
    for (int i = 0; i < w_; ++i) {
      const size_t k = size_t(j) * w_ + i;
      const glm::vec3 d = worldFromMap * mapping::equirectUvToDir({(i + 0.5f) / w_, (j + 0.5f) / h_});
      const glm::dvec3 l = glm::dvec3(img.at(i, j)) * dw;
      x_[k] = d.x, y_[k] = d.y, z_[k] = d.z;
      r_[k] = float(l.r), g_[k] = float(l.g), b_[k] = float(l.b);
    }
  }
  rows_ = true;
  mapFromWorld_ = glm::transpose(glm::dmat3(worldFromMap));
  blocks_ = (w_ + kBlock - 1) / kBlock;
  prefix_.assign(size_t(h_) * (blocks_ + 1) * 9, 0.0);
  for (int j = 0; j < h_; ++j) {
    cosTheta_.push_back(std::cos(conv::kPiD * (j + 0.5) / h_));
    sinTheta_.push_back(std::sin(conv::kPiD * (j + 0.5) / h_));
    double* p = &prefix_[size_t(j) * (blocks_ + 1) * 9];
    for (int b = 0; b < blocks_; ++b) {
      double m[9] = {0};
      for (int i = b * kBlock; i < std::min(w_, (b + 1) * kBlock); ++i) {
        const size_t k = size_t(j) * w_ + i;
        const double d[3] = {x_[k], y_[k], z_[k]}, l[3] = {r_[k], g_[k], b_[k]};
        for (int c = 0; c < 3; ++c)
          for (int a = 0; a < 3; ++a) m[3 * c + a] += l[c] * d[a];
      }
      for (int q = 0; q < 9; ++q) p[9 * (b + 1) + q] = p[9 * b + q] + m[q];
    }
  }
}

GroundTruth::GroundTruth(const std::vector<glm::vec3>& dirs, const std::vector<glm::vec3>& flux)
    : w_(int(dirs.size())), h_(dirs.empty() ? 0 : 1) {
  for (size_t k = 0; k < dirs.size(); ++k) {
    x_.push_back(dirs[k].x), y_.push_back(dirs[k].y), z_.push_back(dirs[k].z);
    r_.push_back(flux[k].r), g_.push_back(flux[k].g), b_.push_back(flux[k].b);
  }
  std::vector<glm::dvec3> d(dirs.begin(), dirs.end());
  tree_ = DirectionTree(d, flux, std::vector<float>(dirs.size(), 0.0f));
}

glm::dvec3 GroundTruth::linearSum(int j, int i0, int i1, glm::dvec3 n) const {
  double e[3] = {0, 0, 0};
  auto texels = [&](int a, int b) {
    for (int i = a; i < b; ++i) {
      const size_t k = size_t(j) * w_ + i;
      const double c = n.x * x_[k] + n.y * y_[k] + n.z * z_[k];
      e[0] += c * r_[k], e[1] += c * g_[k], e[2] += c * b_[k];
    }
  };
  const int b0 = (i0 + kBlock - 1) / kBlock, b1 = i1 / kBlock;
  if (b0 >= b1) {
    texels(i0, i1);
  } else {
    texels(i0, b0 * kBlock);
    texels(b1 * kBlock, i1);
    const double* p = &prefix_[size_t(j) * (blocks_ + 1) * 9];
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) e[c] += n[a] * (p[9 * b1 + 3 * c + a] - p[9 * b0 + 3 * c + a]);
  }
  return {e[0], e[1], e[2]};
}

glm::dvec3 GroundTruth::clampedSum(int j, int i0, int i1, glm::dvec3 n) const {
  glm::dvec3 e(0.0);
  for (int q = i0; q < i1; ++q) {
    const size_t k = size_t(j) * w_ + (q < 0 ? q + w_ : (q >= w_ ? q - w_ : q));  // |q| within a row of the range
    const double c = std::max(n.x * x_[k] + n.y * y_[k] + n.z * z_[k], 0.0);
    e += c * glm::dvec3(r_[k], g_[k], b_[k]);
  }
  return e;
}

// Row j's texel centres lie at polar angle theta_j and azimuths phi_i = (i + 1/2) 2 pi / w - pi,
// where n . d = A + B sin(phi - psi) in the map's frame. The texels strictly inside the run
// where that is positive, with a texel's margin, are summed linearly; the margins clamped.
glm::dvec3 GroundTruth::rowSum(int j, glm::dvec3 n, double my, double radial, double psi) const {
  const double A = my * cosTheta_[j], B = sinTheta_[j] * radial;
  if (!(B > 1e-9) || std::abs(A) >= B * (1.0 + 1e-9)) {
    if (A <= 0.0) return glm::dvec3(0.0);
    return linearSum(j, 0, w_, n);  // the whole row above the horizon
  }
  const double alpha = std::asin(std::clamp(-A / B, -1.0, 1.0));
  // The run phi in (psi + alpha, psi + pi - alpha), in texel units u = (phi + pi) w / (2 pi) - 1/2.
  const double scale = w_ / (2.0 * conv::kPiD);
  const double u0 = (psi + alpha + conv::kPiD) * scale - 0.5, u1 = (psi + conv::kPiD - alpha + conv::kPiD) * scale - 0.5;
  int ia = int(std::floor(u0)) + 2, ib = int(std::ceil(u1)) - 2;  // [ia, ib]: inside, a texel from either end
  if (ib < ia || (ib - ia + 1) + 6 > w_) return clampedSum(j, 0, w_, n);
  const int shift = (ia >= 0 ? ia / w_ : -((-ia + w_ - 1) / w_)) * w_;  // ia into [0, w)
  ia -= shift, ib -= shift;
  glm::dvec3 e = clampedSum(j, ia - 3, ia, n) + clampedSum(j, ib + 1, ib + 4, n);
  if (ib < w_) return e + linearSum(j, ia, ib + 1, n);
  return e + linearSum(j, ia, w_, n) + linearSum(j, 0, ib + 1 - w_, n);
}

glm::dvec3 GroundTruth::irradiance(glm::vec3 n) const {
  if (!rows_) return clampedCosineSum(tree_, glm::dvec3(n));
  const glm::dvec3 nd(n), m = mapFromWorld_ * nd;
  glm::dvec3 e(0.0);
  const double radial = std::sqrt(m.x * m.x + m.z * m.z), psi = std::atan2(m.z, m.x);
  for (int j = 0; j < h_; ++j) e += rowSum(j, nd, m.y, radial, psi);
  return e;
}

glm::dvec3 GroundTruth::irradianceBrute(glm::vec3 n) const {
  glm::dvec3 e(0.0);
  for (int j = 0; j < h_; ++j) {
    const size_t k0 = size_t(j) * w_;
    const float *x = &x_[k0], *y = &y_[k0], *z = &z_[k0], *r = &r_[k0], *g = &g_[k0], *b = &b_[k0];
    float sr = 0, sg = 0, sb = 0;
#pragma omp simd reduction(+ : sr, sg, sb)
    for (int i = 0; i < w_; ++i) {
      const float c = std::max(n.x * x[i] + n.y * y[i] + n.z * z[i], 0.0f);
      sr += c * r[i], sg += c * g[i], sb += c * b[i];
    }
    e += glm::dvec3(sr, sg, sb);
  }
  return e;
}

std::vector<glm::dvec3> GroundTruth::irradiance(const std::vector<glm::vec3>& normals) const {
  std::vector<glm::dvec3> out(normals.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (size_t i = 0; i < normals.size(); ++i) out[i] = irradiance(normals[i]);
  return out;
}

CpuShader groundTruthShader(const Environment& env, int quality) {
  const int f = referenceUpsampling(quality);
  auto gt = f == 1 ? std::make_shared<const GroundTruth>(env)
                   : std::make_shared<const GroundTruth>(bilinearUpsample(env.map, f), glm::transpose(env.envFromWorld));
  return [gt](const Surface& s) { return glm::vec3(gt->irradiance(s.normal)); };
}

MeanRadiance meanRadiance(const Environment& env) {
  const Image& img = env.map.levels[0];
  glm::dvec3 up(0.0), down(0.0);
  double wUp = 0, wDown = 0;
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  const bool aboutY = glm::length(worldFromMap * glm::vec3(0, 1, 0) - glm::vec3(0, 1, 0)) <= 1e-6f;
  for (int j = 0; j < img.height; ++j) {
    const double dw = mapping::equirectTexelSolidAngle(j, img.width, img.height);
    if (aboutY) {
      // A turn about +Y keeps each row in its hemisphere.
      glm::dvec3 row(0.0);
      for (int i = 0; i < img.width; ++i) row += glm::dvec3(img.at(i, j));
      if (2 * j + 1 < img.height) up += row * dw, wUp += dw * img.width;
      else down += row * dw, wDown += dw * img.width;
      continue;
    }
    // Any other axis: each texel by the world height of its centre.
    for (int i = 0; i < img.width; ++i) {
      const glm::vec3 d = worldFromMap * mapping::equirectUvToDir({(i + 0.5f) / img.width, (j + 0.5f) / img.height});
      if (d.y >= 0) up += glm::dvec3(img.at(i, j)) * dw, wUp += dw;
      else down += glm::dvec3(img.at(i, j)) * dw, wDown += dw;
    }
  }
  return {glm::vec3((up + down) / (wUp + wDown)), glm::vec3(up / wUp), glm::vec3(down / wDown)};
}

std::vector<glm::vec3> sphereDirections(int n) {
  std::vector<glm::vec3> d;
  const double golden = conv::kPiD * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - (i + 0.5) * 2.0 / n, r = std::sqrt(1.0 - y * y), phi = golden * i;
    d.emplace_back(float(r * std::cos(phi)), float(y), float(r * std::sin(phi)));
  }
  return d;
}

std::vector<glm::dvec3> shIrradiance(const Environment& env, int order, const std::vector<glm::vec3>& normals) {
  const glm::mat3 worldFromMap = glm::transpose(env.envFromWorld);
  std::vector<glm::vec3> c;
  for (const glm::dvec3& v : sh::irradianceCoeffs(sh::project(env.map.levels[0], order, worldFromMap), sh::Window::None))
    c.emplace_back(v);
  std::vector<glm::dvec3> e(normals.size());
#pragma omp parallel for
  for (size_t k = 0; k < normals.size(); ++k) e[k] = sh::evaluateFloat(c.data(), order, normals[k]);
  return e;
}

}  // namespace shadelab::irradiance
