#include "glossy/glossy_reference.h"

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "mapping/equirect.h"
#include "scene/lights.h"
#include "sh/sh.h"
#include "sh/project.h"

namespace shadelab::glossy {

namespace {
// The Gaussian's g(c) = acos(c)^2 and its derivatives; k = exp(-e g / 2).
struct GaussTerms {
  double k, d1, d2;  // k, k', k''
};
GaussTerms gaussTerms(double c, double e) {
  c = std::clamp(c, -1.0 + 1e-12, 1.0);
  const double t = std::acos(c), s2 = std::max(1.0 - c * c, 0.0), s = std::sqrt(s2);
  // Near c = 1 (s -> 0): g' -> -2 - 2(1 - c)/3, g'' -> 2/3 (their series).
  const double g1 = s < 1e-4 ? -2.0 - 2.0 * (1.0 - c) / 3.0 : -2.0 * t / s;
  const double g2 = s < 1e-4 ? 2.0 / 3.0 : 2.0 * (s - c * t) / (s2 * s);
  const double k = std::exp(-0.5 * e * t * t);
  return {k, -0.5 * e * g1 * k, (0.25 * e * e * g1 * g1 - 0.5 * e * g2) * k};
}
}  // namespace

double LobeOfCosine::d1(double c) const {
  if (lobe == Lobe::Phong) return c > 0.0 ? e * std::pow(c, e - 1.0) : 0.0;
  return gaussTerms(c, e).d1;
}

double LobeOfCosine::d2(double c) const {
  if (lobe == Lobe::Phong) return c > 0.0 ? e * (e - 1.0) * std::pow(c, e - 2.0) : 0.0;
  return gaussTerms(c, e).d2;
}

double LobeOfCosine::maxThird(double c0, double c1) const {
  if (lobe == Lobe::Phong) {
    // The third derivative e (e - 1) (e - 2) c^(e - 3) is monotone in c: largest at an end.
    const double f = std::abs(e * (e - 1.0) * (e - 2.0));
    return f == 0.0 ? 0.0 : f * std::max(std::pow(c0, e - 3.0), std::pow(c1, e - 3.0));
  }
  // The Gaussian's from the slopes of its second derivative between 17 points, with a margin
  // for what lies between them (the interval is a node's, narrow against the lobe's features
  // wherever the bound lets a node be summed whole).
  const double step = (c1 - c0) / 16.0;
  if (!(step > 0.0)) return 0.0;
  double m = 0.0, prev = gaussTerms(c0, e).d2;
  for (int i = 1; i <= 16; ++i) {
    const double cur = gaussTerms(c0 + step * i, e).d2;
    m = std::max(m, std::abs(cur - prev) / step);
    prev = cur;
  }
  return 1.5 * m;
}

DirectionTree equirectTree(const Image& equirect) {
  const Source src = equirectSource(equirect);
  std::vector<glm::vec3> f(src.dir.size());
  std::vector<float> w(src.dir.size());
  for (size_t i = 0; i < f.size(); ++i) {
    f[i] = glm::vec3(src.radiance[i] * src.solidAngle[i]);
    w[i] = float(src.solidAngle[i]);
  }
  return DirectionTree(src.dir, f, w);
}

glm::dvec3 lobeMean(const DirectionTree& t, glm::dvec3 axis, Lobe l, double e, double relTol) {
  const LobeOfCosine k(l, e);
  if (t.nodes().empty()) return glm::dvec3(0.0);
  // The tolerances are per unit solid angle of the lobe's support, so that the nodes summed
  // whole add at most relTol of the sums: first from the map's mean radiance times the lobe's
  // integral (2 pi int k dc), coarsely, then from that first estimate of this pixel's own sums.
  const double lo = std::max(k.cut, -1.0), support = 2.0 * conv::kPiD * (1.0 - lo);
  const int n = 256;
  double lobeIntegral = 0.0;
  for (int i = 0; i < n; ++i) lobeIntegral += k.value(lo + (1.0 - lo) * (i + 0.5) / n);
  lobeIntegral *= support / n;
  const DirectionTree::Moments& root = t.moments()[0];
  const double meanL = (root.flux.r + root.flux.g + root.flux.b) / std::max(root.omega, 1e-300);
  const double coarse = 0.3;  // the first pass only sets the scale of the second
  const LobeSums first = lobeSum(t, axis, k, coarse * meanL * lobeIntegral / support, coarse * lobeIntegral / support);
  const double s1 = std::max(first.s.r + first.s.g + first.s.b, 1e-6 * meanL * lobeIntegral);
  const double w1 = std::max(first.w, 1e-6 * lobeIntegral);
  const LobeSums fine = lobeSum(t, axis, k, relTol * s1 / support, relTol * w1 / support);
  return fine.w > 0.0 ? fine.s / fine.w : glm::dvec3(0.0);
}

}  // namespace shadelab::glossy

namespace shadelab::glossy {

std::vector<double> lobeLegendre(Lobe l, double e, int n) {
  // Composite Simpson over theta in [0, theta_cut]: the integrand k(cos t) P_l(cos t) sin t is
  // smooth there (P_l turns at most l times), 8192 intervals resolve l < 256 to 1e-12.
  const double cut = std::max(lobeCutCos(l, e), -1.0), top = std::acos(cut);
  const int steps = 8192;
  std::vector<double> out(n, 0.0), p(n);
  for (int i = 0; i <= steps; ++i) {
    const double t = top * i / steps, c = std::cos(t), wgt = (i == 0 || i == steps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const double f = lobeWeight(l, c, e) * std::sin(t) * wgt;
    p[0] = 1.0;
    if (n > 1) p[1] = c;
    for (int k = 2; k < n; ++k) p[k] = ((2 * k - 1) * c * p[k - 1] - (k - 1) * p[k - 2]) / k;
    for (int k = 0; k < n; ++k) out[k] += f * p[k];
  }
  for (double& v : out) v *= 2.0 * conv::kPiD * top / (3.0 * steps);
  return out;
}

int lobeShOrder(const std::vector<double>& lambda) {
  const int n = int(lambda.size());
  if (n == 0 || !(lambda[0] > 0.0)) return 0;
  double tail = 0.0;
  for (int k = n - 1; k >= 1; --k) {
    tail += std::abs(lambda[k]) * (2 * k + 1) / (4.0 * conv::kPiD);
    if (tail > kLobeShTail * lambda[0]) return k + 1 <= sh::kMaxProjectOrder ? k + 1 : 0;
  }
  return 1;
}

LobeConvolution::LobeConvolution(const Image& map, Lobe l, double e) : lobe_(l), e_(e) {
  if (size_t(map.width) * map.height <= kSmallMap) {
    small_ = equirectSource(map);
    return;
  }
  const std::vector<double> lambda = lobeLegendre(l, e, 256);
  order_ = map.width >= 2 * sh::kMaxProjectOrder ? lobeShOrder(lambda) : 0;
  if (order_ == 0) {
    tree_ = equirectTree(map);
    return;
  }
  // The same texel-centre sums as the brute force: the map's projection and its solid angle's
  // (a map of ones), in double (the FFT's azimuthal sums).
  const sh::Coeffs radiance = sh::project(map, order_, glm::mat3(1.0f), sh::Azimuthal::Fft);
  const sh::Coeffs ones = sh::project(Image(map.width, map.height, glm::vec3(1.0f)), order_, glm::mat3(1.0f), sh::Azimuthal::Fft);
  sh_.resize(size_t(4) * sh::coeffCount(order_));
  for (int k = 0; k < order_; ++k)
    for (int m = -k; m <= k; ++m) {
      const int i = sh::index(k, m);
      for (int c = 0; c < 3; ++c) sh_[4 * size_t(i) + c] = lambda[k] * radiance[i][c];
      sh_[4 * size_t(i) + 3] = lambda[k] * ones[i].x;
    }
}

glm::dvec3 LobeConvolution::operator()(glm::dvec3 r) const {
  if (!small_.dir.empty()) return bruteForce(small_, r, lobe_, e_);
  if (order_ == 0) return lobeMean(tree_, r, lobe_, e_);
  std::vector<double> y(sh::coeffCount(order_));
  sh::evalBasis(order_, r, y.data());
  double s[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < y.size(); ++i)
    for (int c = 0; c < 4; ++c) s[c] += y[i] * sh_[4 * i + c];
  return s[3] > 0.0 ? glm::dvec3(s[0], s[1], s[2]) / s[3] : glm::dvec3(0.0);
}

}  // namespace shadelab::glossy

namespace shadelab::glossy {

bool LobeQuadrature::needed(const Image& map, double e, int quality) {
  const double texel = conv::kPiD / std::max(map.height, 1) / referenceUpsampling(quality);
  return e > 0.0 && 1.0 / std::sqrt(e) < 2.0 * texel;
}

LobeQuadrature::LobeQuadrature(const Image& map, Lobe l, double e, int quality)
    : map_(Texture2D::fromImage(map, Wrap::Repeat, Wrap::ClampToEdge, false)) {
  const int f = referenceUpsampling(quality);
  azimuths_ = 32 * f;
  const double sigma = 1.0 / std::sqrt(e), top = std::acos(std::max(lobeCutCos(l, e), -1.0));
  const GaussLegendre rule(8 * f);
  for (double a = 0.0, b = sigma / 4.0; a < top; a = b, b *= 2.0) {
    const double hi = std::min(b, top), half = 0.5 * (hi - a), mid = 0.5 * (hi + a);
    for (size_t i = 0; i < rule.x.size(); ++i) {
      const double rho = mid + half * rule.x[i];
      rho_.push_back(rho);
      weight_.push_back(lobeWeight(l, std::cos(rho), e) * std::sin(rho) * half * rule.w[i]);
    }
  }
}

glm::dvec3 LobeQuadrature::operator()(glm::dvec3 r) const {
  const glm::dvec3 t = std::abs(r.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 e1 = glm::normalize(glm::cross(r, t)), e2 = glm::cross(r, e1);
  glm::dvec3 s(0.0);
  double w = 0.0;
  for (int j = 0; j < azimuths_; ++j) {
    const double phi = 2.0 * conv::kPiD * (j + 0.5) / azimuths_;
    const glm::dvec3 e = std::cos(phi) * e1 + std::sin(phi) * e2;
    for (size_t i = 0; i < rho_.size(); ++i) {
      const glm::vec3 d(std::cos(rho_[i]) * r + std::sin(rho_[i]) * e);
      s += weight_[i] * glm::dvec3(map_.bilinear(0, mapping::equirectDirToUv(d)));
      w += weight_[i];
    }
  }
  return w > 0.0 ? s / w : glm::dvec3(0.0);
}

}  // namespace shadelab::glossy
