// polygon-light-exact (src/lighting/polygon_light_exact.cpp, glsl/lighting/polygon_light_exact.glsl):
// the float twin against the double edge formula (scene/lights/polygon.h) over random lights,
// the technique against its reference and the reference's own error, stability where the
// formula is ill-conditioned, and the tolerance catching acos in place of atan2.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "branch_cases.h"
#include "core/conventions.h"
#include "core/diff.h"
#include "frame_check.h"
#include "helpers.h"
#include "render/cpu_renderer.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "scene/lights/polygon.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {
const Technique& technique() { return findTechnique("polygon-light-exact"); }

// The twin's E / L at (p, n) from one light, through the registry (as the renderers call it).
float twinIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, int clip = 0) {
  const Technique& t = technique();
  ParamValues params(t.params);
  params.set("clip", clip);
  const Precomputed pre;
  const Environment env;
  Light unit = L;
  unit.emission = glm::vec3(1.0f);
  const std::vector<Light> lights{unit};
  const CpuShader shade = t.cpu({params, pre, env, lights});
  Surface s{};
  s.position = p, s.normal = n, s.view = n;
  return shade(s).x;
}

// The scale of a light's E / L at p: its area over the squared distance to its centre (the solid
// angle it would subtend facing p), at most pi. The error's floor is 1e-4 of it, as the lab's
// diffs floor theirs at 1e-4 of the image's RMS: a light seen edge-on or mostly below the
// horizon gives little irradiance, and its float error is judged against what it could give.
double irradianceScale(const Light& L, glm::dvec3 p) {
  const glm::dvec3 c(L.position);
  double area2 = 0.0;  // twice the area (a fan from vertex 0 of the convex polygon)
  for (size_t i = 1; i + 1 < L.vertices.size(); ++i)
    area2 += glm::length(glm::cross(glm::dvec3(L.vertices[i] - L.vertices[0]), glm::dvec3(L.vertices[i + 1] - L.vertices[0])));
  const double d2 = glm::dot(c - p, c - p);
  return std::min(0.5 * area2 / d2, conv::kPiD);
}

// A convex polygon light of k vertices (3 to 8; 4 may be a rect), an affine image of the
// regular k-gon, of size `size` about c, its lit side towards `facing`.
Light randomLight(std::mt19937_64& rng, glm::vec3 c, float size, glm::vec3 facing, bool twoSided) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int k = 3 + int(u(rng) * 6.0f) % 6;
  const glm::vec3 m = glm::normalize(facing);
  const glm::vec3 e1 = glm::normalize(glm::cross(std::abs(m.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), m));
  const glm::vec3 e2 = glm::cross(m, e1);
  const float turn = 6.2831853f * u(rng), stretch = 0.4f + 0.6f * u(rng);
  const glm::vec3 a = std::cos(turn) * e1 + std::sin(turn) * e2, b = glm::cross(m, a) * stretch;
  if (k == 4 && u(rng) < 0.5f) return test::rig_detail::rect(c, 0.5f * size * a, 0.5f * size * b, glm::vec3(1.0f), twoSided);
  return test::rig_detail::polygon(test::rig_detail::regular(c, a, b, 0.5f * size, k), glm::vec3(1.0f), twoSided);
}

// Relative error where the light gives at least 1e-2 of its scale (irradianceScale), and the
// error as a share of the scale everywhere (where E is small: a light seen edge-on or mostly
// below the horizon).
// The plain sum in float, -1/2 sum atan2(|a x e|, a.b) n.(a x e)/|a x e| over a light wholly
// above the horizon: what exactEdge's centre-relative form improves on for small and far lights.
float plainSum(const Light& L, glm::vec3 p, glm::vec3 n) {
  float sum = 0.0f;
  for (size_t i = 0; i < L.vertices.size(); ++i) {
    const glm::vec3 v = L.vertices[i], w = L.vertices[(i + 1) % L.vertices.size()];
    const glm::vec3 a = v - p, axe = glm::cross(a, w - v);
    const float s = glm::length(axe);
    if (s > 0.0f) sum += std::atan2(s, glm::dot(a, w - p)) * glm::dot(n, axe) / s;
  }
  return -0.5f * sum;
}

struct Figures {
  double worstRel = 0.0, sumSq = 0.0, worstOfScale = 0.0;
  int count = 0, lit = 0;
  void add(double twin, double exact, double scale) {
    const double err = std::abs(twin - exact);
    worstOfScale = std::max(worstOfScale, err / scale);
    if (exact >= 1e-2 * scale) worstRel = std::max(worstRel, err / exact), sumSq += (err / exact) * (err / exact), ++lit;
    ++count;
  }
  std::string text() const {
    std::ostringstream o;
    o << "relative worst " << worstRel << ", RMS " << std::sqrt(sumSq / std::max(lit, 1)) << " over " << lit << " of " << count
      << " lit to >= 1e-2 of the scale; error over the scale, worst " << worstOfScale;
    return o.str();
  }
};
}  // namespace

TEST_CASE("polygon-light-exact: the float twin against the double edge formula over random lights") {
  // Each class: 400 random lights and shading points p in the unit ball with normals all round
  // (except where the class fixes them).
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto unit = [&] {
    for (;;) {
      const glm::vec3 v(u(rng), u(rng), u(rng));
      if (glm::length(v) > 0.1f && glm::length(v) < 1.0f) return glm::normalize(v);
    }
  };
  struct Class {
    const char* name;
    double rel, ofScale;  // bounds: the measured worst (the MESSAGE) with room for other compilers' rounding
  };
  const Class classes[] = {{"above", 1e-5, 3e-6},     {"straddling", 1e-4, 3e-6},          {"behind", 0, 0},
                           {"grazing", 1, 2e-6},       {"1 mm off", 1e-4, 3e-6},            {"small (1 cm at 1 m)", 2e-5, 1e-6},
                           {"far (10 m at 1 km)", 1e-5, 1e-6}};
  for (const Class& cl : classes) {
    const std::string name = cl.name;
    Figures f, plain;
    for (int i = 0; i < 400; ++i) {
      const glm::vec3 p = 0.8f * u(rng) * unit();
      glm::vec3 n = unit();
      const glm::vec3 d = unit();
      Light L;
      if (name == "above") {
        if (glm::dot(d, n) < 0.0f) n = -n;
        const glm::vec3 dir = glm::normalize(d + 0.3f * n);
        L = randomLight(rng, p + (1.0f + 1.5f * std::abs(u(rng))) * dir, 0.3f + 0.7f * std::abs(u(rng)), -dir + 0.3f * unit(), false);
      } else if (name == "straddling") {
        // Its centre within 0.2 of the size of the horizon: the clip cuts most of them.
        const glm::vec3 t = glm::normalize(d - glm::dot(d, n) * n);
        const float size = 0.5f + std::abs(u(rng));
        L = randomLight(rng, p + 1.2f * t + 0.2f * size * u(rng) * n, size, -t + 0.5f * unit(), u(rng) < 0.0f);
      } else if (name == "behind") {
        // Wholly below the horizon (facing p), or above it showing p its unlit back.
        if (u(rng) < 0.0f) {
          const glm::vec3 t = glm::normalize(d - glm::dot(d, n) * n);
          L = randomLight(rng, p + 1.5f * t - (0.6f + 0.5f * std::abs(u(rng))) * n, 0.5f, -t, true);
        } else {
          if (glm::dot(d, n) < 0.0f) n = -n;
          L = randomLight(rng, p + 1.5f * d, 0.8f, d, false);
        }
      } else if (name == "grazing") {
        // p within 1e-3 of the size of the light's plane, on its lit side: edge-on.
        const glm::vec3 t = glm::normalize(d - glm::dot(d, n) * n), m = glm::normalize(glm::cross(t, unit()));
        L = randomLight(rng, p + 1.5f * t - (1e-3f * std::abs(u(rng)) + 1e-6f) * m, 1.0f, m, false);
      } else if (name == "1 mm off") {
        // p 1 mm below the light's plane, under it or beside it; n towards it or tilted.
        const glm::vec3 m = unit(), t = glm::normalize(glm::cross(m, unit()));
        n = glm::normalize(m + 0.5f * u(rng) * t);
        L = randomLight(rng, p + 1e-3f * m + 0.6f * u(rng) * t, 1.0f, -m, false);
      } else if (name == "small (1 cm at 1 m)") {
        L = randomLight(rng, p + d, 0.01f, -d + 0.5f * unit(), false);
      } else {
        L = randomLight(rng, p + 1000.0f * d, 10.0f, -d + 0.5f * unit(), false);
      }
      REQUIRE_MESSAGE(checkLight(L).empty(), checkLight(L));
      const double exact = polygonLightIrradiance(L, p, n);
      const float twin = twinIrradiance(L, p, n);
      REQUIRE(std::isfinite(twin));
      if (name == "behind") {
        CHECK(exact == 0.0);
        CHECK(twin == 0.0f);
      }
      f.add(twin, exact, irradianceScale(L, p));
      bool above = true;
      for (const glm::vec3& v : L.vertices) above = above && glm::dot(n, v - p) > 0.0f;
      if (above) plain.add(plainSum(L, p, n), exact, irradianceScale(L, p));
    }

    MESSAGE("float twin against double, " << name << ": " << f.text());
    CAPTURE(name);
    CHECK(f.worstRel <= cl.rel);
    CHECK(f.worstOfScale <= cl.ofScale);
    if (name != "behind" && name != "grazing") CHECK(f.lit > 100);  // grazing: all below 1e-2 of the scale
    if (name.rfind("small", 0) == 0 || name.rfind("far", 0) == 0) {
      MESSAGE("  the plain sum in float, where the light is wholly above the horizon: " << plain.text());
      CHECK(plain.worstRel > 30.0 * f.worstRel);
    }
  }
}

namespace {
// The technique's E in double (polygonLightIrradiance) at each pixel: what the float paths approximate.
CpuShader doubleTwin(const ShadeInputs& in) {
  const std::vector<Light> lights(in.lights.begin(), in.lights.end());
  return [=](const Surface& s) {
    glm::dvec3 sum(0.0);
    for (const Light& L : lights) sum += glm::dvec3(L.emission) * polygonLightIrradiance(L, s.position, glm::normalize(glm::dvec3(s.normal)));
    return glm::vec3(sum);
  };
}
}  // namespace

namespace {
const Environment& city() {
  static const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  return env;
}
// The pixel-diff rig's view of the sphere or the plane (tests/test_pixel_diff.cpp), 96x54.
RenderJob jobOn(ObjectKind k, std::vector<Light> lights) {
  RenderJob job;
  job.technique = &technique();
  job.params = ParamValues(technique().params);
  job.camera = k == ObjectKind::Plane ? Camera{{0, 0.6f, 3.2f}, {0, -0.6f, 0}, 50} : Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45};
  job.object.kind = k;
  job.object.center = k == ObjectKind::Plane ? glm::vec3(0, -1, 0) : glm::vec3(0);
  job.object.radius = k == ObjectKind::Plane ? 2.0f : 1.0f;
  job.width = 96, job.height = 54;
  job.env = &city();
  job.lights = std::move(lights);
  return job;
}
DiffStats objectDiff(const Image& a, const Image& b, const RenderJob& job) {
  const PixelMask object = surfaceMask(job);
  return diffImages(a, b, {.mask = &object});
}
// The job rendered with the double form in place of the float twin.
Image renderDouble(const RenderJob& job) {
  Technique dbl = *job.technique;
  dbl.cpu = doubleTwin;
  RenderJob d = job;
  d.technique = &dbl;
  return renderCpu(d, {});
}
}  // namespace

TEST_CASE("polygon-light-exact: GL - the twin and the double form agree per pixel on the sphere and the plane") {
  // The figures behind the tolerance (registry.cpp: kPolygonSliverTolerance): GL against the
  // twin, and each against the double form, over the object.
  GlRenderer gl("osmesa");
  struct Case {
    const char* name;
    RenderJob job;
  };
  const Case cases[] = {{"area rig on the sphere", jobOn(ObjectKind::Sphere, test::areaLightRig())},
                        {"area rig on the plane", jobOn(ObjectKind::Plane, test::areaLightRig())},
                        {"hard rig on the sphere", jobOn(ObjectKind::Sphere, test::shadedOf(technique(), test::hardLightRig()))}};
  for (const Case& c : cases) {
    const Image g = gl.render(c.job, {}), cpu = renderCpu(c.job, {}), dbl = renderDouble(c.job);
    const DiffStats a = objectDiff(g, cpu, c.job), b = objectDiff(cpu, dbl, c.job), d = objectDiff(g, dbl, c.job);
    MESSAGE(std::string(c.name) << ": GL against twin rel RMSE " << a.relRmse << ", p99 " << a.p99Rel << "; twin against double "
                   << b.relRmse << ", p99 " << b.p99Rel << "; GL against double " << d.relRmse << ", p99 " << d.p99Rel);
    CAPTURE(c.name);
    CHECK(technique().tolerance.accepts(a).accepted());
    CHECK(b.relRmse < 1e-6);
    CHECK(b.p99Rel < 5e-4);
  }
}

TEST_CASE("polygon-light-exact: against its reference (the integration over the clipped polygon) whose own error is far smaller") {
  // The reference at quality 1 against quality 4 bounds its own error; the unclipped formula
  // (clip = none) against the same reference is what the clip buys.
  for (ObjectKind k : {ObjectKind::Sphere, ObjectKind::Plane}) {
    RenderJob job = jobOn(k, test::areaLightRig());
    const Image twin = renderCpu(job, {}), ref = renderCpu(job, {}, true);
    job.referenceQuality = 4;
    const Image ref4 = renderCpu(job, {}, true);
    job.params.set("clip", 1);
    const Image unclipped = renderCpu(job, {});
    const DiffStats t = objectDiff(twin, ref, job), r = objectDiff(ref, ref4, job), u = objectDiff(unclipped, ref, job);
    MESSAGE(std::string(objectKindName(k)) << ": twin against the reference rel RMSE " << t.relRmse << " (p99 " << t.p99Rel
                              << "); the reference's own (quality 1 against 4) " << r.relRmse << "; clip = none against it "
                              << u.relRmse << " (p99 " << u.p99Rel << ")");
    CAPTURE(objectKindName(k));
    CHECK(t.relRmse < 1e-5);
    CHECK(r.relRmse < 0.1 * t.relRmse + 1e-7);
    CHECK(u.relRmse > 100.0 * t.relRmse);  // the pentagon straddles both objects' horizons
  }
}

TEST_CASE("polygon-light-exact: stable edge-on - a vertex on the horizon - 1 mm above and 1 km away") {
  // On the plane y = -1 (n = +y): a rect standing on it edge-on to the points of its own plane
  // x = 0.9, a triangle with a vertex on the plane (on every point's horizon), a rect 1 mm above
  // it facing down, a 20 m square 1 km away.
  using namespace test::rig_detail;
  const std::vector<Light> lights = {
      rect({0.9f, -0.6f, -0.3f}, {0, 0.4f, 0}, {0, 0, 0.5f}, glm::vec3(4.0f), true),
      polygon({{-1.0f, -1.0f, -0.6f}, {-0.4f, -0.4f, -0.9f}, {-0.2f, -0.3f, -0.2f}}, {3.0f, 4.0f, 5.0f}, true),
      rect({-0.3f, -0.999f, 0.7f}, {0.3f, 0, 0}, {0, 0, 0.2f}, glm::vec3(2.0f)),  // u x v = -y
      rect({0.0f, 600.0f, -800.0f}, {10.0f, 0, 0}, {0, 6.0f, 8.0f}, glm::vec3(3000.0f)),  // u x v towards the origin
  };
  for (const Light& L : lights) REQUIRE_MESSAGE(checkLight(L).empty(), checkLight(L));
  // At points exactly so (the twin), against the double form.
  const glm::vec3 up(0, 1, 0);
  struct Point {
    const char* what;
    size_t light;
    glm::vec3 p, n;
  };
  const Point points[] = {{"edge-on (in the light's plane)", 0, {0.9f, -1.0f, 0.5f}, up},
                          {"just off the edge-on plane", 0, {0.8999f, -1.0f, 0.5f}, up},
                          {"a vertex on the horizon", 1, {0.3f, -1.0f, 0.1f}, up},
                          {"a vertex on the horizon, tilted", 1, {0.3f, -1.0f, 0.1f}, glm::normalize(glm::vec3(0.01f, 1, 0))},
                          {"1 mm under the rect", 2, {-0.3f, -1.0f, 0.7f}, up},
                          {"1 mm under its edge", 2, {0.0f, -1.0f, 0.7f}, up},
                          {"beside it, 1 mm below its plane", 2, {0.4f, -1.0f, 0.7f}, up},
                          {"1 km away", 3, {0.2f, -1.0f, 0.3f}, up}};
  for (const Point& pt : points) {
    const Light& L = lights[pt.light];
    const double exact = polygonLightIrradiance(L, pt.p, pt.n);
    const float twin = twinIrradiance(L, pt.p, pt.n);
    MESSAGE(std::string(pt.what) << ": double " << exact << ", float twin " << twin);
    CAPTURE(pt.what);
    REQUIRE(std::isfinite(twin));
    CHECK(std::abs(twin - exact) <= 1e-5 * exact + 1e-6 * irradianceScale(L, pt.p));
  }
  // The frame on both backends: finite, and within the tolerance of the twin.
  const RenderJob job = jobOn(ObjectKind::Plane, lights);
  const Image cpu = renderCpu(job, {});
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    const test::FrameVerdict v = test::judgeFrame(gl.render(job, {}), cpu, job, technique().tolerance);
    MESSAGE(std::string(backend) << ": GL against twin rel RMSE " << v.object.relRmse << ", p99 " << v.object.p99Rel);
    CAPTURE(backend);
    CAPTURE(v.why());
    CHECK(v.object.nonFinite == 0);
    CHECK(v.accepted());
  }
}

TEST_CASE("polygon-light-exact: the tolerance catches the seed's acos form in float") {
  // The seed's acos(v_i.v_i+1) normalize(v_i x v_i+1) per edge in place of exactEdge's, and
  // acos(a.b/|a||b|) in place of its atan2 alone, under the hard rig (small, far and near lights).
  const Technique& t = technique();
  const RenderJob job = jobOn(ObjectKind::Sphere, test::shadedOf(t, test::hardLightRig()));
  const Image cpu = renderCpu(job, {});
  GlRenderer gl("osmesa");
  const std::string original = gl.loader().readFile(t.glsl);
  const std::string head = "float exactEdge(vec3 c, vec3 ra, vec3 rb, vec3 e, vec3 n, float R2) {\n";
  const std::string atan = "atan2Accurate(s, q)";
  REQUIRE(original.find(head) != std::string::npos);
  REQUIRE(original.find(atan) != std::string::npos);
  std::string seed = original, acosOnly = original;
  seed.replace(seed.find(head), head.size(),
               head + "  vec3 x_ = cross(c + ra, c + rb);\n  if (length(x_) > 0.0) return acos(clamp(dot(normalize(c + ra), "
                      "normalize(c + rb)), -1.0, 1.0)) * dot(n, normalize(x_));\n  return 0.0;\n");
  acosOnly.replace(acosOnly.find(atan), atan.size(), "acos(clamp(q / (length(a) * length(c + rb)), -1.0, 1.0))");
  for (const auto& [name, text] : {std::pair{"seed form", seed}, std::pair{"acos for atan2", acosOnly}}) {
    gl.loader().setOverride(t.glsl, text);
    gl.clearPrograms();
    const DiffStats d = objectDiff(gl.render(job, {}), cpu, job);
    MESSAGE(std::string(name) << " in GLSL against the twin: rel RMSE " << d.relRmse << ", p99 " << d.p99Rel << ", outliers " << d.outlierFraction);
    CAPTURE(name);
    CHECK_FALSE(t.tolerance.accepts(d).accepted());
  }
  gl.loader().clearOverrides();
}
