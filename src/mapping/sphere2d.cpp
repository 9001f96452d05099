#include "mapping/sphere2d.h"
#include "core/conventions.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace shadelab::mapping {

using conv::kPi;
using conv::kPiD;

// Our axes -> a map frame whose +z is our -Z (the default view), +x ours +X, +y ours +Y... for
// the hemisphere maps the "front" is the view direction.
static glm::vec3 toFrontFrame(glm::vec3 d) { return {d.x, d.y, -d.z}; }
static glm::vec3 fromFrontFrame(glm::vec3 f) { return {f.x, f.y, -f.z}; }

// ------------------------------------------------------------------- dual paraboloid
glm::vec2 paraboloidDirToUv(glm::vec3 d) {
  const glm::vec3 f = toFrontFrame(glm::normalize(d));
  const bool front = f.z >= 0.0f;
  // The back half looks along -z of the frame, mirrored in x so both halves are seen from outside.
  const float z = front ? f.z : -f.z, x = front ? f.x : -f.x;
  const glm::vec2 p = glm::vec2(x, f.y) / (1.0f + z);
  const glm::vec2 st(0.5f * p.x + 0.5f, -0.5f * p.y + 0.5f);
  return {(front ? 0.0f : 0.5f) + 0.5f * st.x, st.y};
}

bool paraboloidUvToDir(glm::vec2 uv, glm::vec3& d) {
  const bool front = uv.x < 0.5f;
  const glm::vec2 st((front ? uv.x : uv.x - 0.5f) * 2.0f, uv.y);
  const glm::vec2 p(2.0f * st.x - 1.0f, -(2.0f * st.y - 1.0f));
  const float q = glm::dot(p, p);
  // Inverse of p = (x, y) / (1 + z) on the unit sphere; |p| > 1 continues onto the other half.
  glm::vec3 f(2.0f * p.x / (1.0f + q), 2.0f * p.y / (1.0f + q), (1.0f - q) / (1.0f + q));
  if (!front) f = glm::vec3(-f.x, f.y, -f.z);
  d = fromFrontFrame(f);
  return q <= 1.0f;
}

// ------------------------------------------------------------------- octahedral
// Octahedron frame: its pole axis (o.z) is our +Y; o.x ours +X, o.y ours +Z.
static glm::vec3 toOct(glm::vec3 d) { return {d.x, d.z, d.y}; }
static glm::vec3 fromOct(glm::vec3 o) { return {o.x, o.z, o.y}; }
static float signNZ(float v) { return v >= 0.0f ? 1.0f : -1.0f; }
static glm::vec2 toUv(glm::vec2 p) { return 0.5f * p + 0.5f; }
static glm::vec2 fromUv(glm::vec2 uv) { return 2.0f * uv - 1.0f; }

glm::vec2 octahedralDirToUv(glm::vec3 d) {
  const glm::vec3 o = toOct(d);
  glm::vec2 p = glm::vec2(o.x, o.y) / (std::abs(o.x) + std::abs(o.y) + std::abs(o.z));
  if (o.z < 0.0f) p = glm::vec2((1.0f - std::abs(p.y)) * signNZ(p.x), (1.0f - std::abs(p.x)) * signNZ(p.y));
  return toUv(p);
}

bool octahedralUvToDir(glm::vec2 uv, glm::vec3& d) {
  const glm::vec2 p = fromUv(uv);
  glm::vec3 o(p.x, p.y, 1.0f - std::abs(p.x) - std::abs(p.y));
  if (o.z < 0.0f) o = glm::vec3((1.0f - std::abs(p.y)) * signNZ(p.x), (1.0f - std::abs(p.x)) * signNZ(p.y), o.z);
  d = fromOct(glm::normalize(o));
  return true;
}

glm::vec2 octahedralEqualAreaDirToUv(glm::vec3 d) {
  const glm::vec3 o = toOct(glm::normalize(d));
  const float r = std::sqrt(std::max(0.0f, 1.0f - std::abs(o.z)));
  const float phi = std::atan2(std::abs(o.y), std::abs(o.x));  // [0, pi/2]
  // Upper half: |u| + |v| = r and phi = (pi/4)((|v| - |u|) / r + 1) (Clarberg 2008, eq. 4).
  float av = 2.0f * r * phi / kPi, au = r - av;
  if (o.z < 0.0f) std::swap(au, av), au = 1.0f - au, av = 1.0f - av;  // fold the lower half out
  return toUv({au * signNZ(o.x), av * signNZ(o.y)});
}

bool octahedralEqualAreaUvToDir(glm::vec2 uv, glm::vec3& d) {
  const glm::vec2 p = fromUv(uv);
  const float dd = 1.0f - (std::abs(p.x) + std::abs(p.y));
  const float r = 1.0f - std::abs(dd);
  const float phi = r < 1e-12f ? 0.0f : (kPi / 4.0f) * ((std::abs(p.y) - std::abs(p.x)) / r + 1.0f);
  const float z = signNZ(dd) * (1.0f - r * r);
  const float s = r * std::sqrt(std::max(0.0f, 2.0f - r * r));
  d = fromOct({signNZ(p.x) * std::cos(phi) * s, signNZ(p.y) * std::sin(phi) * s, z});
  return true;
}

// ------------------------------------------------------------------- sinusoidal
glm::vec2 sinusoidalDirToUv(glm::vec3 d) {
  d = glm::normalize(d);
  const float lat = std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
  const float lon = std::atan2(d.x, -d.z);
  const float x = lon * std::cos(lat);
  return {(x + kPi) / (2.0f * kPi), (0.5f * kPi - lat) / kPi};
}

bool sinusoidalUvToDir(glm::vec2 uv, glm::vec3& d) {
  const float lat = 0.5f * kPi - uv.y * kPi, x = uv.x * 2.0f * kPi - kPi;
  const float c = std::cos(lat);
  const bool valid = std::abs(x) <= kPi * c;
  // Outside the valid area: the nearest valid longitude on this row (gutter fill).
  const float lon = c > 1e-7f ? std::clamp(x / c, -kPi, kPi) : 0.0f;
  d = {c * std::sin(lon), std::sin(lat), -c * std::cos(lon)};
  return valid;
}

// Integral over y in [ya, yb] of |[x0, x1] ∩ [-pi cos y, pi cos y]|, exactly: split where
// pi cos y crosses |x0| or |x1|; on each piece the length is A + B pi cos y.
double sinusoidalTexelSolidAngle(int i, int j, int w, int h) {
  const double x0 = -kPiD + 2.0 * kPiD * i / w, x1 = -kPiD + 2.0 * kPiD * (i + 1) / w;
  const double yb = 0.5 * kPiD - kPiD * j / h, ya = 0.5 * kPiD - kPiD * (j + 1) / h;
  std::vector<double> cuts = {ya, yb};
  for (double x : {x0, x1})
    if (std::abs(x) < kPiD)
      for (double s : {-1.0, 1.0}) {
        const double y = s * std::acos(std::abs(x) / kPiD);
        if (y > ya && y < yb) cuts.push_back(y);
      }
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1], c = kPiD * std::cos(0.5 * (a + b));
    const double hi = std::min(x1, c), lo = std::max(x0, -c);
    if (hi <= lo) continue;
    // hi is x1 (constant) or c; lo is x0 or -c: length = A + B c.
    const double A = (hi == x1 ? x1 : 0.0) - (lo == x0 ? x0 : 0.0);
    const double B = (hi == x1 ? 0.0 : 1.0) + (lo == x0 ? 0.0 : 1.0);
    sum += A * (b - a) + B * kPiD * (std::sin(b) - std::sin(a));
  }
  return sum;
}

// ------------------------------------------------------------------- sphere map
glm::vec2 sphereMapDirToUv(glm::vec3 r) {
  r = glm::normalize(r);
  const float m = std::max(2.0f * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0f) * (r.z + 1.0f)), 1e-20f);
  return {r.x / m + 0.5f, -r.y / m + 0.5f};
}

bool sphereMapUvToDir(glm::vec2 uv, glm::vec3& r) {
  // The ball's normal at disc point p is (p, sqrt(1 - |p|^2)); r = reflect((0, 0, -1), n).
  glm::vec2 p(2.0f * uv.x - 1.0f, -(2.0f * uv.y - 1.0f));
  const float q = glm::dot(p, p);
  const bool valid = q <= 1.0f;
  if (!valid) p /= std::sqrt(q);  // gutter: the rim
  const glm::vec3 n(p.x, p.y, std::sqrt(std::max(0.0f, 1.0f - glm::dot(p, p))));
  r = 2.0f * n.z * n - glm::vec3(0.0f, 0.0f, 1.0f);
  return valid;
}

// The x range of [x0, x1] x [y0, y1] inside the unit disc, split where the disc's edge
// sqrt(1 - x^2) crosses y0 or y1, so that the clipped chord is smooth on each piece; sorted,
// empty when the range misses the disc.
static std::vector<double> discCuts(double x0, double x1, double y0, double y1) {
  std::vector<double> cuts = {std::max(x0, -1.0), std::min(x1, 1.0)};
  if (cuts[0] >= cuts[1]) return {};
  for (double y : {y0, y1})
    if (std::abs(y) < 1.0)
      for (double s : {-1.0, 1.0}) {
        const double x = s * std::sqrt(1.0 - y * y);
        if (x > cuts[0] && x < cuts[1]) cuts.push_back(x);
      }
  std::sort(cuts.begin(), cuts.end());
  return cuts;
}

// Area of [x0, x1] x [y0, y1] inside the unit disc: the clipped chord integrated exactly on each
// piece of discCuts(); G is the antiderivative of sqrt(1 - x^2).
static double discClippedArea(double x0, double x1, double y0, double y1) {
  auto G = [](double x) { return 0.5 * (x * std::sqrt(std::max(0.0, 1.0 - x * x)) + std::asin(std::clamp(x, -1.0, 1.0))); };
  const std::vector<double> cuts = discCuts(x0, x1, y0, y1);
  double sum = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1], mid = 0.5 * (a + b), g = std::sqrt(std::max(0.0, 1.0 - mid * mid));
    const double hi = std::min(y1, g), lo = std::max(y0, -g);
    if (hi <= lo) continue;
    const double A = (hi == y1 ? y1 : 0.0) - (lo == y0 ? y0 : 0.0);
    const double B = (hi == y1 ? 0.0 : 1.0) + (lo == y0 ? 0.0 : 1.0);
    sum += A * (b - a) + B * (G(b) - G(a));
  }
  return sum;
}

double sphereMapTexelSolidAngle(int i, int j, int w, int h) {
  const double x0 = 2.0 * i / w - 1.0, x1 = 2.0 * (i + 1) / w - 1.0;
  const double y0 = 1.0 - 2.0 * (j + 1) / h, y1 = 1.0 - 2.0 * j / h;
  return 4.0 * discClippedArea(x0, x1, y0, y1);
}

float paraboloidTexelSolidAngleAt(glm::vec3 d, float n) {
  const glm::vec3 f = glm::normalize(toFrontFrame(d));
  const float z = std::abs(f.z), q = (1.0f - z) / (1.0f + z);
  return 4.0f * (4.0f / (n * n)) / ((1.0f + q) * (1.0f + q));
}

float octahedralTexelSolidAngleAt(glm::vec3 d, float n) {
  const glm::vec3 o = d / (std::abs(d.x) + std::abs(d.y) + std::abs(d.z));
  const float l = glm::length(o);
  return (4.0f / (n * n)) / (l * l * l);
}

float octahedralEqualAreaTexelSolidAngleAt(glm::vec3, float n) { return 4.0f * conv::kPi / (n * n); }
float sinusoidalTexelSolidAngleAt(glm::vec3, float n) { return conv::kPi * conv::kPi / (n * n); }
float sphereMapTexelSolidAngleAt(glm::vec3, float n) { return 16.0f / (n * n); }

// ------------------------------------------------------------------- quadrature helpers
// 8-point Gauss-Legendre on [a, b] of f.
template <class F>
static double gauss8(double a, double b, F&& f) {
  static constexpr double x[8] = {0.0198550717512319, 0.1016667612931866, 0.2372337950418355, 0.4082826787521751,
                                  0.5917173212478249, 0.7627662049581645, 0.8983332387068134, 0.9801449282487681};
  static constexpr double w[8] = {0.0506142681451881, 0.1111905172266872, 0.1568533229389436, 0.1813418916891810,
                                  0.1813418916891810, 0.1568533229389436, 0.1111905172266872, 0.0506142681451881};
  double s = 0.0;
  for (int k = 0; k < 8; ++k) s += w[k] * f(a + (b - a) * x[k]);
  return s * (b - a);
}

// Integral over the part of [x0, x1] x [y0, y1] inside the unit disc of a radial density, as
// integral over x of inner(x, lo(x), hi(x)), by Gauss-Legendre on each piece of discCuts().
template <class Inner>
static double discIntegral(double x0, double x1, double y0, double y1, Inner&& inner) {
  const std::vector<double> cuts = discCuts(x0, x1, y0, y1);
  double sum = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k)
    sum += gauss8(cuts[k], cuts[k + 1], [&](double x) {
      const double g = std::sqrt(std::max(0.0, 1.0 - x * x));
      const double lo = std::max(y0, -g), hi = std::min(y1, g);
      return hi > lo ? inner(x, lo, hi) : 0.0;
    });
  return sum;
}

// Texel (i, j) of one disc image of size n (x right, y up in [-1, 1]).
static void discTexel(int i, int j, int n, double& x0, double& x1, double& y0, double& y1) {
  x0 = 2.0 * i / n - 1.0;
  x1 = 2.0 * (i + 1) / n - 1.0;
  y0 = 1.0 - 2.0 * (j + 1) / n;
  y1 = 1.0 - 2.0 * j / n;
}

double paraboloidTexelSolidAngle(int i, int j, int /*w: both halves are h x h*/, int h) {
  const int n = h;
  double x0, x1, y0, y1;
  discTexel(i % n, j, n, x0, x1, y0, y1);
  // d Omega = 4 dx dy / (1 + x^2 + y^2)^2; inner: integral dy / (a^2 + y^2)^2, a^2 = 1 + x^2,
  // = y / (2 a^2 (a^2 + y^2)) + atan(y / a) / (2 a^3).
  return discIntegral(x0, x1, y0, y1, [](double x, double lo, double hi) {
    const double a2 = 1.0 + x * x, a = std::sqrt(a2);
    auto F = [&](double y) { return y / (2.0 * a2 * (a2 + y * y)) + std::atan(y / a) / (2.0 * a2 * a); };
    return 4.0 * (F(hi) - F(lo));
  });
}

double angularTexelSolidAngle(int i, int j, int w, int) {
  double x0, x1, y0, y1;
  discTexel(i, j, w, x0, x1, y0, y1);
  // rho = theta / pi: d Omega = sin(theta) d theta d phi = pi sin(pi rho) / rho dA.
  return discIntegral(x0, x1, y0, y1, [](double x, double lo, double hi) {
    return gauss8(lo, hi, [&](double y) {
      const double r = std::sqrt(x * x + y * y);
      return r > 1e-12 ? kPiD * std::sin(kPiD * r) / r : kPiD * kPiD;
    });
  });
}

// Solid angle of the spherical triangle a, b, c (unit vectors): Van Oosterom & Strackee 1983.
static double triangleSolidAngle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const double num = glm::dot(a, glm::cross(b, c));
  const double den = 1.0 + glm::dot(a, b) + glm::dot(b, c) + glm::dot(c, a);
  return std::abs(2.0 * std::atan2(num, den));
}

double octahedralTexelSolidAngle(int i, int j, int w, int h) {
  // Texel corners in p = 2 uv - 1; texel edges at p = 0 fall on texel boundaries only for even
  // sizes, so the square is clipped by both axes and both diagonals |p.x| + |p.y| = 1.
  const double px0 = 2.0 * i / w - 1.0, px1 = 2.0 * (i + 1) / w - 1.0;
  const double py0 = 2.0 * j / h - 1.0, py1 = 2.0 * (j + 1) / h - 1.0;
  std::vector<glm::dvec2> poly = {{px0, py0}, {px1, py0}, {px1, py1}, {px0, py1}};
  // Sutherland-Hodgman against a half-plane n.p <= c.
  auto clip = [](const std::vector<glm::dvec2>& in, glm::dvec2 n, double c) {
    std::vector<glm::dvec2> out;
    for (size_t k = 0; k < in.size(); ++k) {
      const glm::dvec2 a = in[k], b = in[(k + 1) % in.size()];
      const double da = glm::dot(n, a) - c, db = glm::dot(n, b) - c;
      if (da <= 0) out.push_back(a);
      if ((da < 0) != (db < 0) && da != db) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
  };
  double total = 0.0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      for (int inner = 0; inner < 2; ++inner) {
        // One octant of the square: quadrant (sx, sy), inside (upper half) or outside the diamond.
        std::vector<glm::dvec2> piece = clip(poly, {-sx, 0}, 0);
        piece = clip(piece, {0, -sy}, 0);
        piece = inner ? clip(piece, {sx, sy}, 1) : clip(piece, {-sx, -sy}, -1);
        if (piece.size() < 3) continue;
        std::vector<glm::dvec3> v;
        for (const glm::dvec2& p : piece) {
          glm::vec3 d;
          octahedralUvToDir(glm::vec2(0.5 * p + 0.5), d);
          v.push_back(glm::normalize(glm::dvec3(d)));
        }
        for (size_t k = 1; k + 1 < v.size(); ++k) total += triangleSolidAngle(v[0], v[k], v[k + 1]);
      }
  return total;
}

// ------------------------------------------------------------------- angular probe
glm::vec2 angularDirToUv(glm::vec3 d) {
  d = glm::normalize(d);
  const float s = std::sqrt(d.x * d.x + d.y * d.y);
  const float r = std::atan2(s, d.z) / kPi;  // theta / pi, theta from +z
  const glm::vec2 p = s > 0.0f ? glm::vec2(d.x, d.y) * (r / s) : glm::vec2(0.0f);
  return {0.5f * p.x + 0.5f, -0.5f * p.y + 0.5f};
}

bool angularUvToDir(glm::vec2 uv, glm::vec3& d) {
  glm::vec2 p(2.0f * uv.x - 1.0f, -(2.0f * uv.y - 1.0f));
  const float r = glm::length(p);
  const bool valid = r <= 1.0f;
  const float theta = std::min(r, 1.0f) * kPi;
  const glm::vec2 dir2 = r > 0.0f ? p / r : glm::vec2(0.0f);
  d = {dir2.x * std::sin(theta), dir2.y * std::sin(theta), std::cos(theta)};
  return valid;
}

}  // namespace shadelab::mapping
