#include "brdf/ltc_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <filesystem>
#include <memory>

#include "brdf/ggx_microfacet.h"
#include "core/conventions.h"
#include "core/error.h"
#include "core/image_codec.h"
#include "core/paths.h"

namespace shadelab::ltc {
namespace {

constexpr double kPi = conv::kPiD;

// f = f_s(v, l) cos(n.l) of GGX with F = 1, and the density of ggx::sampleHalfVector's l.
double brdfCos(glm::dvec3 v, glm::dvec3 l, double alpha, double& pdf) {
  pdf = 0.0;
  const glm::dvec3 hv = v + l;
  const double len = glm::length(hv);
  if (!(len > 1e-12)) return 0.0;
  const glm::dvec3 h = hv / len;
  pdf = ggx::reflectedPdf(h.z, glm::dot(v, h), alpha);
  if (!(l.z > 0.0)) return 0.0;
  return ggx::ggxD(h.z, alpha) * ggx::smithVisibility(l.z, v.z, alpha) * l.z;
}

glm::dvec3 reflectedSample(glm::dvec3 v, double u1, double u2, double alpha) {
  const glm::dvec3 h = ggx::sampleHalfVector(u1, u2, alpha);
  return 2.0 * glm::dot(v, h) * h - v;
}

struct Moments {
  double norm = 0, fresnel = 0;
  glm::dvec3 meanDir{0, 0, 1};
};

// The integrals of f and f (1 - v.h)^5 and f's mean direction, by sampling f's half vectors.
Moments moments(glm::dvec3 v, double alpha, int samples) {
  Moments m;
  glm::dvec3 dir(0.0);
  for (int j = 0; j < samples; ++j)
    for (int i = 0; i < samples; ++i) {
      const glm::dvec3 l = reflectedSample(v, (i + 0.5) / samples, (j + 0.5) / samples, alpha);
      double pdf;
      const double f = brdfCos(v, l, alpha, pdf);
      if (!(pdf > 0.0) || !(f > 0.0)) continue;
      const double w = f / pdf, vh = glm::dot(v, glm::normalize(v + l)), x = 1.0 - vh;
      m.norm += w;
      m.fresnel += w * x * x * x * x * x;
      dir += w * l;
    }
  const double n2 = double(samples) * samples;
  m.norm /= n2, m.fresnel /= n2;
  dir.y = 0.0;  // isotropic: the mean lies in the plane of n and v
  if (glm::length(dir) > 0.0) m.meanDir = glm::normalize(dir);
  return m;
}

// Nelder & Mead 1965, with the usual coefficients (reflection 1, expansion 2, contraction 1/2,
// shrink 1/2); k <= 3 parameters. Returns the best vertex; `evaluations` counts calls of f.
template <int K>
std::array<double, K> nelderMead(std::array<double, K> start, std::array<double, K> step, int maxEvaluations,
                                 const std::function<double(const std::array<double, K>&)>& f, double& best,
                                 int& evaluations) {
  using P = std::array<double, K>;
  std::array<P, K + 1> x;
  std::array<double, K + 1> fx;
  x[0] = start;
  for (int k = 0; k < K; ++k) {
    x[k + 1] = start;
    x[k + 1][k] += step[k];
  }
  evaluations = 0;
  for (int k = 0; k <= K; ++k) fx[k] = f(x[k]), ++evaluations;
  auto along = [](const P& a, const P& b, double t) {  // a + t (b - a)
    P r;
    for (int k = 0; k < K; ++k) r[k] = a[k] + t * (b[k] - a[k]);
    return r;
  };
  while (evaluations < maxEvaluations) {
    std::array<int, K + 1> order;
    for (int k = 0; k <= K; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int lo = order[0], hi = order[K], second = order[K - 1];
    // Converged: the values agree to 1e-9, or the simplex has shrunk to 1e-9 of its scale.
    double size = 0.0;
    for (int k = 0; k <= K; ++k)
      for (int d = 0; d < K; ++d) size = std::max(size, std::fabs(x[k][d] - x[lo][d]) / (1e-3 + std::fabs(x[lo][d])));
    if (fx[hi] - fx[lo] <= 1e-9 * std::fabs(fx[lo]) || size < 1e-9) break;
    P centroid{};
    for (int k = 0; k <= K; ++k)
      if (k != hi)
        for (int d = 0; d < K; ++d) centroid[d] += x[k][d] / K;
    const P xr = along(centroid, x[hi], -1.0);
    const double fr = f(xr);
    ++evaluations;
    if (fr < fx[lo]) {
      const P xe = along(centroid, x[hi], -2.0);
      const double fe = f(xe);
      ++evaluations;
      if (fe < fr) x[hi] = xe, fx[hi] = fe;
      else x[hi] = xr, fx[hi] = fr;
    } else if (fr < fx[second]) {
      x[hi] = xr, fx[hi] = fr;
    } else {
      const bool outside = fr < fx[hi];
      const P xc = outside ? along(centroid, xr, 0.5) : along(centroid, x[hi], 0.5);
      const double fc = f(xc);
      ++evaluations;
      if (fc < (outside ? fr : fx[hi])) {
        x[hi] = xc, fx[hi] = fc;
      } else {
        for (int k = 0; k <= K; ++k)
          if (k != lo) {
            x[k] = along(x[lo], x[k], 0.5);
            fx[k] = f(x[k]);
            ++evaluations;
          }
      }
    }
  }
  int lo = 0;
  for (int k = 1; k <= K; ++k)
    if (fx[k] < fx[lo]) lo = k;
  best = fx[lo];
  return x[lo];
}

// The paper's MIS estimate of the mean of g(|f - A D|) over the stratified grid: each sample of
// both strategies (the lobe's and GGX's half vectors) weighs by the balance heuristic 1 / (p_D + p_f).
template <class G>
double overBothStrategies(const Lobe& lobe, double norm, glm::dvec3 v, double alpha, int samples, G g) {
  double sum = 0.0;
  for (int j = 0; j < samples; ++j)
    for (int i = 0; i < samples; ++i) {
      const double u1 = (i + 0.5) / samples, u2 = (j + 0.5) / samples;
      for (const glm::dvec3 l : {lobe.sample(u1, u2), reflectedSample(v, u1, u2, alpha)}) {
        double pb;
        const double fb = brdfCos(v, l, alpha, pb), pl = lobe.eval(l), p = pl + pb;
        if (p > 0.0) sum += g(std::fabs(fb - norm * pl)) / p;
      }
    }
  return sum / (double(samples) * samples);
}

// The fit's residual: the mean |f - A D| relative to A.
double residualOf(const Lobe& lobe, double norm, glm::dvec3 v, double alpha, int samples) {
  return overBothStrategies(lobe, norm, v, alpha, samples, [](double e) { return e; }) / norm;
}

// Fits one texel from the seed's parameters (isotropic: m11 = m22, m13 = 0, about n).
Texel fitTexel(glm::dvec3 v, double alpha, const Texel& seed, bool isotropic, const FitOptions& o) {
  const Moments mo = moments(v, alpha, 2 * o.samples);
  Texel t;
  t.norm = mo.norm, t.fresnel = mo.fresnel;
  t.meanDir = isotropic ? glm::dvec3(0, 0, 1) : mo.meanDir;
  auto lobeOf = [&](double m11, double m22, double m13) {
    return Lobe::fromParams(std::max(std::fabs(m11), kMinAlpha), std::max(std::fabs(m22), kMinAlpha), m13, t.meanDir);
  };
  // Steps of 5% of each seed value (at least 1e-4): sharp lobes have matrices near 1e-4.
  auto stepOf = [](double x) { return 0.05 * std::max(std::fabs(x), 2e-3); };
  if (isotropic) {
    std::function<double(const std::array<double, 1>&)> f = [&](const std::array<double, 1>& p) {
      return fitObjective(lobeOf(p[0], p[0], 0.0), t.norm, v, alpha, o.samples);
    };
    const auto p = nelderMead<1>({seed.m11}, {stepOf(seed.m11)}, o.maxEvaluations, f, t.objective, t.evaluations);
    t.m11 = t.m22 = std::max(std::fabs(p[0]), kMinAlpha), t.m13 = 0.0;
  } else {
    std::function<double(const std::array<double, 3>&)> f = [&](const std::array<double, 3>& p) {
      return fitObjective(lobeOf(p[0], p[1], p[2]), t.norm, v, alpha, o.samples);
    };
    const auto p = nelderMead<3>({seed.m11, seed.m22, seed.m13}, {stepOf(seed.m11), stepOf(seed.m22), stepOf(seed.m13)},
                                 o.maxEvaluations, f, t.objective, t.evaluations);
    t.m11 = std::max(std::fabs(p[0]), kMinAlpha), t.m22 = std::max(std::fabs(p[1]), kMinAlpha), t.m13 = p[2];
  }
  const Lobe lobe = lobeOf(t.m11, t.m22, t.m13);
  // M^-1 in row-major terms (glm is column-major: inv[col][row]), scaled so its (y, y) entry is 1.
  const double s = lobe.inv[1][1];
  t.a = lobe.inv[0][0] / s, t.b = lobe.inv[2][0] / s, t.c = lobe.inv[0][2] / s, t.d = lobe.inv[2][2] / s;
  t.residual = residualOf(lobe, t.norm, v, alpha, o.samples);
  return t;
}

}  // namespace

double texelRoughness(int i, int n) { return double(i) / double(n - 1); }
double texelCosTheta(int j, int n) {
  const double y = double(j) / double(n - 1);
  return std::max(1.0 - y * y, std::cos(kMaxTheta));
}

Lobe Lobe::fromParams(double m11, double m22, double m13, glm::dvec3 meanDir) {
  const glm::dvec3 z = meanDir, x(z.z, 0.0, -z.x), y(0.0, 1.0, 0.0);
  Lobe L;
  L.m = glm::dmat3(m11 * x, m22 * y, m13 * x + z);  // columns: M e_x, M e_y, M e_z
  L.inv = glm::inverse(L.m);
  L.detInv = std::fabs(glm::determinant(L.inv));
  return L;
}

double Lobe::eval(glm::dvec3 w) const {
  const glm::dvec3 wo = inv * w;
  const double len = glm::length(wo);
  if (!(len > 0.0)) return 0.0;
  const double z = wo.z / len;
  return z > 0.0 ? z / kPi * detInv / (len * len * len) : 0.0;
}

glm::dvec3 Lobe::sample(double u1, double u2) const {
  const double r = std::sqrt(u1), phi = 2.0 * kPi * u2;
  const glm::dvec3 wo(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(1.0 - u1, 0.0)));
  return glm::normalize(m * wo);
}

// What the fit minimises: the mean |f - A D|^3.
double fitObjective(const Lobe& lobe, double norm, glm::dvec3 v, double alpha, int samples) {
  return overBothStrategies(lobe, norm, v, alpha, samples, [](double e) { return e * e * e; });
}

Table fitTable(const FitOptions& o) {
  const int n = o.size;
  SHADELAB_ASSERT(n >= 2 && o.samples >= 1, "ltc::fitTable: size >= 2, samples >= 1");
  Table t;
  t.size = n;
  t.texels.resize(size_t(n) * n);
  auto viewOf = [n](int j) {
    const double c = texelCosTheta(j, n);
    return glm::dvec3(std::sqrt(std::max(1.0 - c * c, 0.0)), 0.0, c);
  };
  auto alphaOf = [n](int i) { return std::max(ggx::alphaFromRoughness(texelRoughness(i, n)), kMinAlpha); };
  // Normal incidence, roughest first: each seeded by the next rougher (roughness 1 by the cosine).
  // The seed's m11 is scaled by the ratio of the alphas: at normal incidence m11 follows alpha
  // closely, and the smoothest texels are far apart in alpha (1e-4 against 2.5e-4 at 64^2).
  Texel seed;
  double seedAlpha = 1.0;
  for (int i = n - 1; i >= 0; --i) {
    seed.m11 = seed.m22 = seed.m11 * alphaOf(i) / seedAlpha;
    t.texels[size_t(i)] = fitTexel(viewOf(0), alphaOf(i), seed, true, o);
    seed = t.texels[size_t(i)], seedAlpha = alphaOf(i);
  }
  std::vector<int> columns = o.columns;
  if (columns.empty())
    for (int i = n - 1; i >= 0; --i) columns.push_back(i);
  // Each column along the view angle, seeded by the texel before it: columns are independent.
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < int(columns.size()); ++k) {
    const int i = columns[size_t(k)];
    for (int j = 1; j < n; ++j)
      t.texels[size_t(j) * n + i] = fitTexel(viewOf(j), alphaOf(i), t.texels[size_t(j - 1) * n + i], false, o);
  }
  return t;
}

std::vector<float> packTable(const Table& t) {
  const int n = t.size;
  std::vector<float> rgb(size_t(2 * n) * n * 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Texel& x = t.at(i, j);
      float* left = &rgb[(size_t(j) * 2 * n + i) * 3];
      float* right = &rgb[(size_t(j) * 2 * n + n + i) * 3];
      left[0] = float(x.a), left[1] = float(x.b), left[2] = float(x.c);
      right[0] = float(x.d), right[1] = float(x.norm), right[2] = float(x.fresnel);
    }
  return rgb;
}

std::string tableFileName(int size, bool half) { return "ggx-" + std::to_string(size) + (half ? ".slh" : ".slf"); }

}  // namespace shadelab::ltc

namespace shadelab::ltc {
std::vector<float> readTableFile(const std::string& path, int size) {
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such LTC table (`shadelab ltc fit` writes it)");
  const std::unique_ptr<codec::Decoder> d = codec::openPacked(path);
  const codec::Header& h = d->header();
  if (h.width != 2 * size || h.height != size)
    throw Error(path + ": an LTC table of " + std::to_string(h.width) + "x" + std::to_string(h.height) + " (expected " +
                std::to_string(2 * size) + "x" + std::to_string(size) + " for size " + std::to_string(size) + ")");
  std::vector<float> rgb(size_t(h.width) * h.height * 3);
  d->readRgb(rgb.data());
  for (size_t k = 0; k < rgb.size(); ++k)
    if (!std::isfinite(rgb[k])) throw Error(path + ": texel " + std::to_string(k / 3) + " is not finite");
  return rgb;
}

TableTextures loadTableTextures(int size, bool half) {
  const std::vector<float> rgb = readTableFile(shadelab::dataDir() + "/media/ltc/" + tableFileName(size, half), size);
  Image matrix(size, size), amplitude(size, size);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const float* left = &rgb[(size_t(j) * 2 * size + i) * 3];
      const float* right = &rgb[(size_t(j) * 2 * size + size + i) * 3];
      matrix.at(i, j) = glm::vec3(left[0], left[1], left[2]);
      amplitude.at(i, j) = glm::vec3(right[0], right[1], right[2]);
    }
  return {Texture2D::fromImage(std::move(matrix), Wrap::ClampToEdge, Wrap::ClampToEdge, false),
          Texture2D::fromImage(std::move(amplitude), Wrap::ClampToEdge, Wrap::ClampToEdge, false)};
}

std::vector<ParamSpec> tableParams() {
  std::vector<std::string> sides;
  for (int n : kTableSizes) sides.push_back(std::to_string(n));
  return {ParamSpec::choice("table_size", sides, int(sides.size()) - 1, "the fitted table's side (media/ltc/ggx-<n>)"),
          ParamSpec::choice("precision", {"float", "half"}, 0, "the table as stored: 32-bit or half floats")};
}

TableTextures loadTableTextures(const ParamValues& p) {
  return loadTableTextures(std::stoi(p.choice("table_size")), p.choiceAs<bool>("precision", {{"float", false}, {"half", true}}));
}

glm::mat3 ltcLookup(const Texture2D& matrix, const Texture2D& amplitude, float roughness, float nv, glm::vec3& dnf) {
  const float size = float(matrix.width());
  const glm::vec2 uv = glm::vec2(roughness, std::sqrt(1.0f - std::clamp(nv, 0.0f, 1.0f))) * ((size - 1.0f) / size) + 0.5f / size;
  const glm::vec3 abc = matrix.bilinear(0, uv);
  dnf = amplitude.bilinear(0, uv);
  // M^-1 = [[a, 0, b], [0, 1, 0], [c, 0, d]] (glm's columns below).
  return glm::mat3(glm::vec3(abc.x, 0.0f, abc.z), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(abc.y, 0.0f, dnf.x));
}
}  // namespace shadelab::ltc
