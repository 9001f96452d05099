// Every registered technique: GPU (osmesa, egl) against its CPU twin within the technique's
// named tolerance, on every object, and proof that the tolerance catches an altered shader.
#include <doctest/doctest.h>

#include "core/diff.h"
#include "helpers.h"
#include "render/frame.h"
#include "technique/registry.h"

using namespace shadelab;

namespace {

struct Scene {
  ObjectKind kind;
  Camera camera;
};
const Scene kScenes[] = {
    {ObjectKind::Sphere, Camera{{0, 0.6f, 3.2f}, {0, 0, 0}, 45}},
    {ObjectKind::Torus, Camera{{0, 2.0f, 2.2f}, {0, 0, 0}, 45}},
    {ObjectKind::Plane, Camera{{0, 0.6f, 3.2f}, {0, -0.6f, 0}, 50}},
};

RenderJob jobFor(const Technique& t, const Scene& s, const Environment& env) {
  RenderJob j;
  j.technique = &t;
  j.params = ParamValues(t.params);
  j.camera = s.camera;
  j.object.kind = s.kind;
  j.object.center = s.kind == ObjectKind::Plane ? glm::vec3(0, -1, 0) : glm::vec3(0);
  j.object.radius = s.kind == ObjectKind::Plane ? 2.0f : s.kind == ObjectKind::Torus ? 0.8f : 1.0f;
  j.object.minorRadius = 0.3f;
  j.width = 320;
  j.height = 180;
  j.env = &env;
  return j;
}

bool within(const DiffStats& d, const Tolerance& tol) {
  return d.nonFinite == 0 && d.relRmse <= tol.relRmse && d.outlierFraction <= tol.outlierFraction;
}

// A shader whose result is off by `factor`: shade() renamed and wrapped.
std::string scaled(std::string text, const char* factor) {
  const std::string sig = "vec3 shade(Surface s)";
  const size_t at = text.find(sig);
  REQUIRE(at != std::string::npos);
  text.replace(at, sig.size(), "vec3 shade_unaltered(Surface s)");
  return text + "\nvec3 shade(Surface s) { return shade_unaltered(s) * " + factor + "; }\n";
}

// One realistic slip per technique (a technique added later falls back to the scaled one).
std::string realisticBug(const Technique& t, std::string text) {
  auto swap = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, "mutation target not found in " << t.glsl << ": " << from);
    text.replace(at, from.size(), to);
    return text;
  };
  if (t.name == "equirect-mirror") return swap("normalize(s.normal + s.dNdx)", "s.normal");  // LOD ignores curvature
  if (t.name == "lambert-directional") return swap("max(dot(n, l), 0.0)", "abs(dot(n, l))");  // light from behind
  if (t.name == "lambert") return swap("max(dot(n, l), 0.0)", "abs(dot(n, l))");
  if (t.name == "phong") return swap("(exponent + 2.0) / (2.0 * PI)", "(exponent + 1.0) / (2.0 * PI)");  // normalisation
  if (t.name == "blinn-phong") return swap("(exponent + 8.0) / (8.0 * PI)", "(exponent + 2.0) / (2.0 * PI)");  // Phong's
  if (t.name == "light-vector") return swap("eG += el.g * l;", "eG += el.r * l;");  // channels crossed
  if (t.name == "wrap-lighting") return swap("(1.0 + cWrap)", "(1.0 + cWrap * cWrap)");
  if (t.name == "sphere-light-seed") return swap("max(dot(n, l), 0.0)", "abs(dot(n, l))");
  if (t.name == "sphere-light-exact") return swap("dot(n, toLight) / sqrt(d2)", "dot(n, normalize(toLight + n))");
  if (t.name == "irradiance-map") return swap("(uv.y * (h - 1.0) + 0.5) / h", "uv.y");  // rows as the env's
  if (t.name == "sh-irradiance") return swap("vec3(normal.z, normal.x, normal.y)", "normal");  // SH axes not mapped
  if (t.name == "hemisphere-exact") return swap("float c = n.y;", "float c = n.z;");  // Z-up seed axes
  if (t.name == "hemisphere-sine") return swap("PI * (a * sky + (1.0 - a) * ground)", "PI * a * sky + (1.0 - a) * ground");  // the seed's missing pi
  if (t.name == "ambient-cube") return swap("n.y < 0.0 ? 3 : 2", "n.y < 0.0 ? 2 : 3");  // faces swapped
  if (t.name == "sh-basis") return swap("vec3(normal.z, normal.x, normal.y)", "normal");  // SH axes not mapped
  if (t.name == "matcap") return swap("0.5 - 0.5 * dot(n, y)", "0.5 + 0.5 * dot(n, y)");  // image rows upside down
  if (t.name == "constant-ambient") return swap("PI * la", "la");  // radiance for irradiance
  return scaled(text, "1.01");
}

const Environment& cityEnv() {
  static const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  return env;
}

}  // namespace

TEST_CASE("pixel diff: every technique - GPU vs CPU twin - within its named tolerance") {
  const Environment& env = cityEnv();
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    for (const Technique& t : techniques())
      for (const Scene& s : kScenes) {
        CAPTURE(backend);
        CAPTURE(t.name);
        CAPTURE(objectKindName(s.kind));
        const RenderJob job = jobFor(t, s, env);
        const Precomputed pre = precomputeFor(job);
        const DiffStats d = diffImages(gl.render(job, pre), renderCpu(job, pre));
        CAPTURE(d.relRmse);
        CAPTURE(d.outlierFraction);
        CAPTURE(t.tolerance.reason);
        CHECK(within(d, t.tolerance));
      }
  }
}

TEST_CASE("pixel diff: each tolerance catches a shader 1% off and a realistic slip") {
  const Environment& env = cityEnv();
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    for (const Technique& t : techniques()) {
      CAPTURE(backend);
      CAPTURE(t.name);
      const std::string original = gl.loader().readFile(t.glsl);
      for (const std::string& altered : {scaled(original, "1.01"), realisticBug(t, original)}) {
        const RenderJob job = jobFor(t, kScenes[0], env);
        const Precomputed pre = precomputeFor(job);
        gl.loader().setOverride(t.glsl, altered);
        gl.clearPrograms();
        const DiffStats d = diffImages(gl.render(job, pre), renderCpu(job, pre));
        CAPTURE(d.relRmse);
        CAPTURE(d.outlierFraction);
        CHECK_FALSE(within(d, t.tolerance));
      }
      gl.loader().clearOverrides();
      gl.clearPrograms();
    }
  }
}

TEST_CASE("pixel diff: the seam and the poles of the equirect map match the twin (no mip line)") {
  // Looking along the seam (phi = +-pi is +Z in the map): a mip-selection line would show as a
  // column of blurred pixels on the GPU only.
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 0.0f, 0.0f);
  const Technique& t = findTechnique("equirect-mirror");
  for (const Camera cam : {Camera{{0, 0, 0}, {0, 0, 1}, 60}, Camera{{0, 0, 0}, {0, 1, 0.0001f}, 60}}) {
    RenderJob job = jobFor(t, kScenes[0], env);
    job.camera = cam;
    job.object.center = glm::vec3(0, -100, 0);  // out of view: background only
    for (const char* backend : {"osmesa", "egl"}) {
      GlRenderer gl(backend);
      const DiffStats d = diffImages(gl.render(job, {}), renderCpu(job, {}));
      CAPTURE(backend);
      CHECK(within(d, t.tolerance));
      CHECK(d.p99Rel < 0.01);
    }
  }
}
