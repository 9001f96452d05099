// The GGX light references (lighting/area_reference.h) against their slow check, the same
// integral as first made (integrateAboutSlow: no cuts at the azimuth integrand's kinks, the
// tube's arcs marched; every diffuse part by quadrature), on a grid of every light kind above,
// straddling the horizon, just above the floor and of no size, seen from n.v 1 down to grazing,
// at roughness 0.02 to 1. Each must agree with the other within their own errors (quality 1
// against 4, as bench states them); and the check must catch a light 1e-3 of its size too big.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/conventions.h"
#include "lighting/area_reference.h"
#include "scene/lights/polar.h"
#include "scene/lights.h"
#include "helpers.h"

using namespace shadelab;

namespace {

// Agreement: |fast - slow| within kBound times the sum of the two own errors (an estimate: 3,
// as tests/test_reference_edges.cpp's kBound), plus kFloor of the value: the slow check's own
// error misses some of its error, as its azimuth pieces stop at 1/1024 of the range whatever
// the quality (a rect's irradiance about n is 2e-5 off the closed form at quality 1 and 16
// alike, the fast one 1e-15) and the tube's arcs are marched on the float drawn shape.
constexpr double kBound = 3.0, kFloor = 5e-5;
// The fast quadrature against a closed form: double rounding over a few thousand nodes.
constexpr double kExactFloor = 1e-12;

struct Case {
  std::string name;
  Light light;
};

Light made(Light L) {
  L.emission = glm::vec3(1.0f, 0.7f, 0.4f);
  deriveLight(L);
  REQUIRE(checkLight(L) == "");
  return L;
}

// p = 0, n = +y: each kind above, straddling the horizon, just above the floor, and of no size.
std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& [where, y] : std::vector<std::pair<std::string, float>>{{"above", 1.2f}, {"straddling", 0.05f}, {"1e-3 above the floor", -1.0f}}) {
    const bool low = y < 0.0f;
    {
      Light L = exampleLight(LightKind::Sphere);
      L.radius = 0.3f;
      L.position = low ? glm::vec3(0.9f, 0.301f, 0.2f) : glm::vec3(0.8f, y, 0.3f);
      out.push_back({"sphere " + where, made(L)});
    }
    {
      Light L = exampleLight(LightKind::Disc);
      L.radius = 0.4f;
      L.position = low ? glm::vec3(0.7f, 0.001f, 0.1f) : glm::vec3(0.6f, y, -0.2f);
      L.direction = low ? glm::vec3(0, -1, 0) : glm::normalize(glm::vec3(-1.0f, -0.3f, 0.2f));
      out.push_back({"disc " + where, made(L)});
    }
    {
      Light L = exampleLight(LightKind::Rect);
      L.position = low ? glm::vec3(0.6f, 0.001f, 0.0f) : glm::vec3(-0.7f, y, 0.2f);
      // Lit side half_u x half_v: -y (towards the floor) when low, else +x (towards p).
      test::setHalfEdges(L, low ? glm::vec3(0.3f, 0.0f, 0.0f) : glm::vec3(0.0f, 0.3f, 0.0f), glm::vec3(0.0f, 0.0f, 0.4f));
      out.push_back({"rect " + where, made(L)});
    }
    {
      Light L = exampleLight(LightKind::Polygon);
      const float h = low ? 0.001f : y;
      L.vertices = low ? std::vector<glm::vec3>{{0.3f, h, 0.4f}, {0.5f, h, -0.2f}, {0.9f, h, 0.5f}}
                       : std::vector<glm::vec3>{{0.4f, h - 0.3f, 0.6f}, {0.7f, h + 0.3f, 0.5f}, {0.6f, h + 0.2f, -0.4f}};
      L.twoSided = true;
      out.push_back({"polygon " + where, made(L)});
    }
    {
      Light L = exampleLight(LightKind::Tube);
      L.radius = 0.08f;
      L.vertices = low ? std::vector<glm::vec3>{{0.3f, 0.081f, -0.5f}, {0.5f, 0.081f, 0.6f}}
                       : std::vector<glm::vec3>{{-0.6f, y - 0.2f, 0.5f}, {0.7f, y + 0.1f, 0.4f}};
      out.push_back({"tube " + where, made(L)});
    }
  }
  {
    Light L = exampleLight(LightKind::Tube);  // its ends met: a sphere
    L.vertices = {{0.5f, 0.6f, 0.2f}, {0.5f, 0.6f, 0.2f}};
    L.radius = 0.2f;
    out.push_back({"tube of equal ends", made(L)});
  }
  for (LightKind k : {LightKind::Sphere, LightKind::Disc, LightKind::Tube}) {
    Light L = exampleLight(k);
    L.radius = 0.0f;
    out.push_back({std::string(lightKindName(k)) + " of no size", made(L)});
  }
  {
    Light L = exampleLight(LightKind::Point);
    L.position = glm::vec3(0.4f, 0.9f, 0.3f);
    out.push_back({"point", made(L)});
    Light D = exampleLight(LightKind::Directional);
    out.push_back({"directional", made(D)});
  }
  return out;
}

glm::dvec3 viewAt(double nv) { return glm::dvec3(-std::sqrt(1.0 - nv * nv), nv, 0.0); }

double maxAbs(glm::dvec3 a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }

struct Agreement {
  double diff, own, scale;
  bool holds() const { return diff <= kBound * own + kFloor * scale; }
};

// Fast against slow at p = 0, n = +y; fastLight may differ from L (the check must catch that).
Agreement agreement(const Light& L, const Light& fastLight, double nv, double roughness) {
  const glm::dvec3 p(0.0), n(0, 1, 0), v = viewAt(nv);
  const GgxMaterial m{glm::dvec3(0.5, 0.3, 0.2), glm::dvec3(0.04, 0.5, 1.0), roughness};
  const std::vector<Light> slowLights{L}, fastLights{fastLight};
  const glm::dvec3 f1 = ggxUnderLightsReference(fastLights, p, n, v, m, 1), f4 = ggxUnderLightsReference(fastLights, p, n, v, m, 4);
  const glm::dvec3 s1 = ggxUnderLightsReferenceSlow(slowLights, p, n, v, m, 1), s4 = ggxUnderLightsReferenceSlow(slowLights, p, n, v, m, 4);
  return {maxAbs(f1 - s1), maxAbs(f1 - f4) + maxAbs(s1 - s4), std::max(maxAbs(s4), 1e-300)};
}

}  // namespace

TEST_CASE("light reference fast: agrees with the slow check within their own errors - every kind - horizon - grazing - roughness 0.02") {
  int compared = 0, lit = 0;
  double worst = 0.0;
  for (const Case& c : cases()) {
    for (double nv : {1.0, 0.4, 0.03})
      for (double roughness : {0.02, 0.1, 0.5, 1.0}) {
        const Agreement a = agreement(c.light, c.light, nv, roughness);
        CAPTURE(c.name);
        CAPTURE(nv);
        CAPTURE(roughness);
        CAPTURE(a.diff);
        CAPTURE(a.own);
        CAPTURE(a.scale);
        CHECK(a.holds());
        ++compared;
        if (a.scale > 1e-6) ++lit, worst = std::max(worst, a.diff / a.scale);
      }
    if (lightHasNoSize(c.light)) {
      // A light of no size gives nothing, fast as slow, as the point and segment it shrank to do (none).
      const Agreement a = agreement(c.light, c.light, 0.4, 0.1);
      CHECK(a.scale == 1e-300);
      CHECK(a.diff == 0.0);
    }
  }
  MESSAGE(compared << " cases, " << lit << " lit; worst relative difference " << worst);
  CHECK(lit > 100);  // the grid sees the lights
}

namespace {
// The irradiance integrated about `axis` at quality 1 against its closed form, within kBound times
// its own error (quality 1 against 4) plus kExactFloor; returns quality 1's value.
double checkIrradianceAbout(const Light& L, glm::dvec3 p, glm::dvec3 n, glm::dvec3 axis, double width, double exact) {
  const double q1 = integrateAbout(L, p, n, axis, width, 1, clampedCosine, &n).x;
  const double q4 = integrateAbout(L, p, n, axis, width, 4, clampedCosine, &n).x;
  CAPTURE(width);
  CAPTURE(q1);
  CAPTURE(exact);
  CHECK(std::abs(q1 - exact) <= kBound * std::abs(q1 - q4) + kExactFloor);
  return q1;
}
}  // namespace

TEST_CASE("light reference fast: its geometry gives the closed-form irradiance about any axis - a tube of equal ends is the sphere") {
  const glm::dvec3 p(0.0), n(0, 1, 0);
  int compared = 0;
  double worst = 0.0;
  for (const Case& c : cases()) {
    const LightKindSpec& k = lightKindSpec(c.light.kind);
    Light asSphere = c.light;  // a tube of equal ends: its sphere's exact irradiance
    if (c.light.kind == LightKind::Tube && c.light.vertices[0] == c.light.vertices[1]) asSphere.kind = LightKind::Sphere;
    const LightKindSpec& exactKind = lightKindSpec(asSphere.kind);
    if (!exactKind.exactIrradiance || !k.intersect) continue;
    const double exact = exactKind.exactIrradiance(asSphere, p, n);
    for (double nv : {1.0, 0.4, 0.03}) {
      const glm::dvec3 v = viewAt(nv), mirror = 2.0 * glm::dot(n, v) * n - v;
      for (double width : {1e-3, 0.1}) {
        CAPTURE(c.name);
        CAPTURE(nv);
        const double q1 = checkIrradianceAbout(c.light, p, n, mirror, width, exact);
        worst = std::max(worst, std::abs(q1 - exact) / std::max(exact, 1e-300));
        ++compared;
      }
    }
  }
  MESSAGE(compared << " cases against the closed form, worst relative error " << worst);
  CHECK(compared >= 60);
  // GGX over a tube of equal ends is GGX over the sphere of its radius.
  for (const Case& c : cases()) {
    if (c.light.kind != LightKind::Tube || c.light.vertices[0] != c.light.vertices[1] || lightHasNoSize(c.light)) continue;
    Light S = exampleLight(LightKind::Sphere);
    S.position = c.light.vertices[0], S.radius = c.light.radius, S.emission = c.light.emission;
    deriveLight(S);
    for (double roughness : {0.02, 0.3})
      for (double nv : {1.0, 0.4, 0.03}) {
        const glm::dvec3 t = ggxSpecularFromLight(c.light, p, n, viewAt(nv), glm::dvec3(1.0), roughness, 1);
        const glm::dvec3 s = ggxSpecularFromLight(S, p, n, viewAt(nv), glm::dvec3(1.0), roughness, 1);
        CAPTURE(roughness);
        CAPTURE(nv);
        CHECK(maxAbs(t - s) <= 1e-9 * maxAbs(s) + kExactFloor);
      }
  }
}

TEST_CASE("light reference fast: the check catches a light 1e-3 of its size too big") {
  int caught = 0, tried = 0;
  for (const Case& c : cases()) {
    if (lightHasNoSize(c.light) || c.light.kind == LightKind::Point || c.light.kind == LightKind::Directional) continue;
    Light bigger = c.light;
    if (bigger.kind == LightKind::Rect) {
      test::setHalfEdges(bigger, test::halfEdge(bigger, "half_u") * 1.001f, test::halfEdge(bigger, "half_v") * 1.001f);
    } else if (bigger.kind == LightKind::Polygon) {
      for (glm::vec3& x : bigger.vertices) x = c.light.position + (x - c.light.position) * 1.001f;
    } else {
      bigger.radius *= 1.001f;
    }
    deriveLight(bigger);
    const Agreement a = agreement(c.light, bigger, 0.4, 0.5);
    ++tried;
    if (!a.holds()) ++caught;
  }
  MESSAGE("a light 1e-3 too big caught in " << caught << " of " << tried);
  CHECK(caught == tried);
}

TEST_CASE("light reference fast: GGX's integrand many at once (SIMD lanes) is the one at a time - every kind - grazing - roughness 0.02") {
  // The same nodes, f in lanes or one by one: only rounding apart (sums of a few thousand terms).
  constexpr double kLanesAgree = 1e-12;
  const glm::dvec3 p(0.0), n(0, 1, 0);
  int compared = 0;
  for (const Case& c : cases()) {
    if (lightHasNoSize(c.light) || !lightKindSpec(c.light.kind).intersect) continue;
    for (double nv : {1.0, 0.4, 0.03})
      for (double roughness : {0.02, 0.3, 1.0}) {
        const glm::dvec3 v = viewAt(nv), mirror = 2.0 * glm::dot(n, v) * n - v;
        const GgxLobe lobe{n, v, glm::dvec3(0.04, 0.5, 1.0), roughness * roughness};
        const double width = lobe.alpha * std::max(nv, 0.02);
        const GaussLegendre radial = polarRadialRule(1);
        const glm::dvec3 one = integrateAbout(c.light, p, n, mirror, width, 1, radial, ggxTimesCosine, nullptr, &lobe);
        const glm::dvec3 many = integrateAbout(c.light, p, n, mirror, width, 1, radial, ggxTimesCosine, ggxTimesCosineMany, &lobe);
        CAPTURE(c.name);
        CAPTURE(nv);
        CAPTURE(roughness);
        CAPTURE(one.z);
        CAPTURE(many.z);
        CHECK(maxAbs(one - many) <= kLanesAgree * std::max(maxAbs(one), 1e-300));
        ++compared;
      }
  }
  CHECK(compared >= 100);
  // And the reference with a diffuse part (the tube's and disc's with the specular, over the same nodes) is the
  // specular from ggxSpecularFromLight (one at a time) plus the diffuse, each at its own error.
  for (const Case& c : cases()) {
    if (lightHasNoSize(c.light) || c.light.kind != LightKind::Tube) continue;
    const GgxMaterial metal{glm::dvec3(0.0), glm::dvec3(0.04, 0.5, 1.0), 0.3};
    const std::vector<Light> lights{c.light};
    const glm::dvec3 v = viewAt(0.4);
    const glm::dvec3 ref = ggxUnderLightsReference(lights, p, n, v, metal, 1);
    const glm::dvec3 spec = glm::dvec3(c.light.emission) * ggxSpecularFromLight(c.light, p, n, v, metal.f0, metal.roughness, 1);
    CAPTURE(c.name);
    CHECK(maxAbs(ref - spec) <= kLanesAgree * std::max(maxAbs(spec), 1e-300));
  }
}

TEST_CASE("light reference fast: the closed-form irradiance about an axis turned away from the light - its radial ends compared in tan(rho / 2) up to pi") {
  // The axis just above the horizon on the far side from the light: the lights' centres lie 113 to
  // 180 deg from it, where tan(rho / 2) is large (infinite at the last piece's end) and pieces run in rho.
  const glm::dvec3 p(0.0), n(0, 1, 0);
  int compared = 0;
  for (const Case& c : cases()) {
    const LightKindSpec& k = lightKindSpec(c.light.kind);
    if (!k.exactIrradiance || !k.intersect || lightHasNoSize(c.light)) continue;
    const glm::dvec3 toC = glm::dvec3(c.light.position) - p, flat(toC.x, 0.0, toC.z);
    if (!(glm::length(flat) > 1e-6)) continue;
    const glm::dvec3 axis = glm::normalize(-glm::normalize(flat) + 0.05 * n);
    CHECK(glm::dot(axis, glm::normalize(toC)) < -0.3);  // the light's centre over 107 deg from the axis (113 at the nearest case)
    const double exact = k.exactIrradiance(c.light, p, n);
    for (double width : {1e-3, 0.1}) {
      CAPTURE(c.name);
      checkIrradianceAbout(c.light, p, n, axis, width, exact);
      ++compared;
    }
  }
  CHECK(compared >= 12);
}
