// References at the edges (issue "right at the edges"): each reference's own error (quality 1
// against 4, as bench states it) held against its true error (against a closed form, or an
// independent sum in double over a finer grid of the bilinear map) on cases chosen to break it:
// maps of 8 x 4 and 64 x 32 texels, constant and with one hot texel; GGX from roughness 0.02 to
// 1 and Phong lobes from exponent 1 to 1e5, grazing views included; lights just above, in, across
// the surface and of no size. Where the own error is small the reference must be right: the true
// error stays within kBound times the stated one plus kFloor. The table is printed.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "brdf/ggx_microfacet.h"
#include "core/texture.h"
#include "mapping/equirect.h"
#include "scene/environment.h"
#include "scene/lights.h"
#include "technique/registry.h"
#include "helpers.h"

using namespace shadelab;

namespace {

// The own error is an estimate (quality 4 halves the grid, so it reads about 3/4 of a
// second-order error: tests/test_split_sum.cpp); 3 leaves room for the cases where q4 has
// converged less than that. kFloor: float twins' summation (~1e-6 relative) on top.
constexpr double kBound = 3.0, kFloor = 1e-5;

struct Row {
  std::string name;
  double stated, truth;
};

std::string table(const std::vector<Row>& rows) {
  std::ostringstream o;
  char line[200];
  std::snprintf(line, sizeof line, "%-58s %12s %12s\n", "case", "stated own", "true error");
  o << line;
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "%-58s %12.3g %12.3g%s\n", r.name.c_str(), r.stated, r.truth,
                  r.truth <= kBound * r.stated + kFloor ? "" : "   <- the estimate does not hold");
    o << line;
  }
  return o.str();
}

void check(const std::vector<Row>& rows) {
  MESSAGE("\n" << table(rows));
  for (const Row& r : rows) {
    CAPTURE(r.name);
    CHECK(r.truth <= kBound * r.stated + kFloor);
  }
}

Image constantMap(int w, int h) { return Image(w, h, glm::vec3(1.0f)); }
Image hotTexelMap(int w, int h) {
  Image m(w, h, glm::vec3(0.0f));
  m.at(w / 3, h / 4) = glm::vec3(1000.0f);
  return m;
}
// Towards the hot texel's centre, moved by `off` texels in u and v (the lobe then sees it, and
// off the centre its bilinear spread).
glm::dvec3 towardsHot(int w, int h, double off) {
  return glm::normalize(glm::dvec3(mapping::equirectUvToDir({float((w / 3 + 0.5 + off) / w), float((h / 4 + 0.5 + off) / h)})));
}

// Surface at normal n seen at n.v = nv (world axes: the environments here are not rotated).
Surface surfaceAt(glm::dvec3 n, double nv) {
  const glm::dvec3 t = glm::normalize(glm::cross(n, glm::dvec3(1, 0, 0)));
  Surface s{};
  s.normal = glm::vec3(n);
  s.view = glm::vec3(nv * n + std::sqrt(1.0 - nv * nv) * t);
  return s;
}

// The map's bilinear function (GL's, as the techniques read it) on a 2^k finer grid, summed in
// double: k(l) over every cell centre with its solid angle. Independent of the references' own
// sums (no tree, no cells, no quadrature).
template <class K>
glm::dvec3 bilinearSum(const Image& map, int factor, K&& kernel, double& weight) {
  const Texture2D t = Texture2D::fromImage(map, Wrap::Repeat, Wrap::ClampToEdge, false);
  const Image fine = bilinearUpsample(t, factor);
  glm::dvec3 s(0.0);
  weight = 0.0;
  for (int y = 0; y < fine.height; ++y) {
    const double t0 = conv::kPiD * y / fine.height, t1 = conv::kPiD * (y + 1) / fine.height, theta = 0.5 * (t0 + t1);
    const double omega = (std::cos(t0) - std::cos(t1)) * 2.0 * conv::kPiD / fine.width;
    for (int x = 0; x < fine.width; ++x) {
      const double phi = ((x + 0.5) / fine.width - 0.5) * 2.0 * conv::kPiD;
      const glm::dvec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
      const double k = kernel(d) * omega;
      s += k * glm::dvec3(fine.at(x, y));
      weight += k;
    }
  }
  return s;
}

double relErr(glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) / std::max(glm::length(b), 1e-300); }

// ggx-split-sum's reference at quality 1 and 4 for roughness r, F0 = 1 and no multiple
// scattering (so that a constant map gives A + B). It keeps copies of what it reads.
std::pair<CpuShader, CpuShader> ggxReferences(const Technique& t, const Environment& env, double r) {
  ParamValues p(t.params);
  p.set("roughness", float(r));
  p.set("f0", glm::vec3(1.0f));
  p.set("multiscatter", false);
  const Precomputed pre;
  return {t.reference(ShadeInputs{p, pre, env, {}, 1}), t.reference(ShadeInputs{p, pre, env, {}, 4})};
}

}  // namespace

TEST_CASE("reference edges: GGX's full integral on 8 x 4 and 64 x 32 maps from roughness 0.02 to 1 - grazing included") {
  const Technique& t = findTechnique("ggx-split-sum");
  std::vector<Row> rows;
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.8, 0.2));
  for (int h : {4, 32}) {
    const Environment env = makeEnvironment(constantMap(2 * h, h), 0.0f, 0.0f, "ones");
    for (double r : {0.02, 0.1, 0.4, 1.0}) {
      const auto [q1, q4] = ggxReferences(t, env, r);
      for (double nv : {1.0, 0.3, 0.05}) {
        const Surface s = surfaceAt(n, nv);
        const glm::dvec2 ab = ggx::splitSumDfg(glm::dot(glm::dvec3(s.normal), glm::dvec3(s.view)), r * r, 256);
        const glm::dvec3 a(q1(s)), b(q4(s)), exact(ab.x + ab.y);
        rows.push_back({"ones " + std::to_string(2 * h) + "x" + std::to_string(h) + ", roughness " + std::to_string(r).substr(0, 4) +
                            ", n.v " + std::to_string(nv).substr(0, 4),
                        relErr(a, b), relErr(a, exact)});
      }
    }
  }
  // One hot texel (1000 in 8 x 4 zeros): against the bilinear map summed on a 128 x finer grid.
  const Image hot = hotTexelMap(8, 4);
  const Environment env = makeEnvironment(hot, 0.0f, 0.0f, "hot");
  for (double r : {0.4, 1.0}) {
    const auto [q1, q4] = ggxReferences(t, env, r);
    for (double nv : {1.0, 0.3}) {
      const Surface s = surfaceAt(towardsHot(8, 4, 0.3), nv);
      const glm::dvec3 nn(s.normal), v(s.view);
      double w;
      const glm::dvec3 truth = bilinearSum(hot, 128, [&](glm::dvec3 l) {
        const double nl = glm::dot(nn, l);
        return nl > 0.0 ? ggx::ggxSpecular(nn, v, l, glm::dvec3(1.0), r * r).x * nl : 0.0;
      }, w);
      const glm::dvec3 a(q1(s)), b(q4(s));
      rows.push_back({"hot texel 8x4, roughness " + std::to_string(r).substr(0, 4) + ", n.v " + std::to_string(nv).substr(0, 4),
                      relErr(a, b), relErr(a, truth)});
    }
  }
  check(rows);
}

TEST_CASE("reference edges: glossy lobes on 8 x 4 and 64 x 32 maps from exponent 1 to 1e5") {
  const Technique& t = findTechnique("glossy-cube");
  std::vector<Row> rows;
  for (int h : {4, 32})
    for (bool isHot : {false, true}) {
      const Image map = isHot ? hotTexelMap(2 * h, h) : constantMap(2 * h, h);
      const Environment env = makeEnvironment(map, 0.0f, 0.0f, "map");
      for (double e : {1.0, 64.0, 1e3, 1e5}) {
        if (isHot && e > 1e3) continue;  // the independent sum's cells (0.003 rad) cannot resolve a lobe of 0.003
        ParamValues p(t.params);
        p.set("exponent", float(e));
        const Precomputed pre;
        const CpuShader q1 = t.reference(ShadeInputs{p, pre, env, {}, 1}), q4 = t.reference(ShadeInputs{p, pre, env, {}, 4});
        for (double off : {0.0, 0.6}) {
        if (!isHot && off > 0.0) continue;
        const Surface s = surfaceAt(towardsHot(2 * h, h, off), 1.0);
        const glm::dvec3 r(s.normal);  // v = n: the lobe's axis is n
        glm::dvec3 truth(1.0);
        if (isHot) {
          double w = 0.0;
          const glm::dvec3 sum = bilinearSum(map, 2048 / (2 * h), [&](glm::dvec3 l) {
            const double c = glm::dot(r, l);
            return c > 0.0 ? std::pow(c, e) : 0.0;
          }, w);
          truth = sum / w;
        }
        const glm::dvec3 a(q1(s)), b(q4(s));
        rows.push_back({std::string(isHot ? "hot texel " : "ones ") + std::to_string(2 * h) + "x" + std::to_string(h) + ", exponent " +
                            std::to_string(int(e)) + (isHot ? (off > 0.0 ? ", 0.6 texel off it" : ", at it") : ""),
                        relErr(a, b), relErr(a, truth)});
        }
      }
    }
  check(rows);
}

TEST_CASE("reference edges: lights just above - in - across the surface and of no size against their closed forms") {
  std::vector<Row> rows;
  const glm::dvec3 n(0, 1, 0);
  struct Case {
    std::string name;
    Light light;
    glm::dvec3 p;
  };
  std::vector<Case> cases;
  for (double height : {1e-6, 1e-3, 0.1}) {
    Light L = exampleLight(LightKind::Rect);
    L.position = glm::vec3(0.0f, float(height), 0.0f);
    test::setHalfEdges(L, glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, 0.5f));  // lit side x x z = -y: the floor
    deriveLight(L);
    for (glm::dvec3 p : {glm::dvec3(0.1, 0, 0.2), glm::dvec3(0.49, 0, 0.0), glm::dvec3(0.51, 0, 0.0)})
      cases.push_back({"rect " + std::to_string(height).substr(0, 8) + " m above, p at x " + std::to_string(p.x).substr(0, 4), L, p});
  }
  {
    Light L = exampleLight(LightKind::Rect);  // upright, half below the floor: the horizon cuts it
    L.position = glm::vec3(0.0f, 0.0f, -0.3f);
    test::setHalfEdges(L, glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.0f, 0.4f, 0.0f));  // lit side x x y = +z: towards p
    deriveLight(L);
    cases.push_back({"rect across the floor", L, glm::dvec3(0.1, 0, 0.2)});
    Light T = L;
    T.position = glm::vec3(0.0f, 0.0f, 0.0f);
    test::setHalfEdges(T, glm::vec3(0.5f, 0.0f, 0.0f), glm::vec3(0.0f, 0.0f, 0.5f));
    deriveLight(T);
    cases.push_back({"rect in the floor's plane (touching)", T, glm::dvec3(0.1, 0, 0.2)});
  }
  for (double d : {1e-6, 1e-3}) {
    Light S = exampleLight(LightKind::Sphere);
    S.position = glm::vec3(0.0f, float(0.5 + d), 0.0f);
    S.radius = 0.5f;
    deriveLight(S);
    cases.push_back({"sphere " + std::to_string(d).substr(0, 8) + " m above", S, glm::dvec3(0.0, 0, 0.0)});
  }
  {
    Light S = exampleLight(LightKind::Sphere);
    S.position = glm::vec3(0.0f, 0.2f, 0.0f);  // its centre above, half of it below the floor
    S.radius = 0.5f;
    deriveLight(S);
    cases.push_back({"sphere across the floor", S, glm::dvec3(0.8, 0, 0.0)});
    Light Z = S;
    Z.radius = 0.0f;
    deriveLight(Z);
    cases.push_back({"sphere of no size", Z, glm::dvec3(0.8, 0, 0.0)});
  }
  for (const Case& c : cases) {
    const LightKindSpec& k = lightKindSpec(c.light.kind);
    REQUIRE(bool(k.exactIrradiance));
    const std::vector<Light> one{c.light};
    const glm::dvec3 e1 = referenceIrradiance(one, c.p, n, GaussLegendre(kReferenceOrder));
    const glm::dvec3 e4 = referenceIrradiance(one, c.p, n, GaussLegendre(kReferenceOrder * 4));
    const glm::dvec3 exact = glm::dvec3(c.light.emission) * k.exactIrradiance(c.light, c.p, n);
    // Relative to the light's largest irradiance (pi L): a point where it is 0 has no relative error.
    const double scale = conv::kPiD * 5.0;
    rows.push_back({c.name, glm::length(e1 - e4) / scale, glm::length(e1 - exact) / scale});
  }
  check(rows);
}
