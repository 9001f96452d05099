// Every registered technique: GPU (osmesa, egl) against its CPU twin within the technique's
// named tolerance on every branch a user can reach (tests/branch_cases.h: the defaults on every
// object, each sweep value, choice option and flag), and proof that the tolerances catch an
// altered shader. One CTest test per technique, registered from the registry at start-up.
#include <doctest/doctest.h>

#include <algorithm>

#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <sstream>
#include <utility>

#include "branch_cases.h"
#include "frame_check.h"
#include "core/diff.h"
#include "glsl_uniforms.h"
#include "helpers.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/job.h"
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
const Scene& sceneOf(ObjectKind k) {
  for (const Scene& s : kScenes)
    if (s.kind == k) return s;
  FAIL("no test scene for object " << objectKindName(k));
  return kScenes[0];
}

// The branch cases' frame: small, so that every branch of every technique fits the suite's time
// (a 96x54 sphere still spans ~1700 pixels, every normal facing the camera).
constexpr int kBranchWidth = 96, kBranchHeight = 54;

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
  j.lights = test::caseLights(t);
  return j;
}

// The one acceptance rule (core/diff.h: Tolerance::accepts), as compare and the app apply it.
bool within(const DiffStats& d, const Tolerance& tol) { return tol.accepts(d).accepted(); }
// The rule these tests applied before it was one: relative RMSE and outliers only, p99 ignored
// (kept to prove what the one rule adds: "pixel diff: the one rule fails a systematic ...").
bool withinWithoutP99(const DiffStats& d, const Tolerance& tol) {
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

// One realistic slip per technique: its shader text, the edit, and the mistake it stands for. A
// technique with none (one added later) gets the scaled shader twice; a row naming no registered
// technique fails "pixel diff: every realistic slip names a technique" (a rename cannot drop one).
struct Slip {
  const char *technique, *from, *to, *mistake;
};
constexpr Slip kSlips[] = {
    {"equirect-mirror", "environmentRadiance(r, dx, dy)", "environmentRadiance(r, 0.5 * dx, 0.5 * dy)", "LOD from half a pixel"},
    {"lambert-directional", "max(dot(n, l), 0.0)", "abs(dot(n, l))", "light from behind"},
    {"lambert", "max(dot(n, l), 0.0)", "abs(dot(n, l))", "light from behind"},
    {"phong", "(exponent + 2.0) / (2.0 * PI)", "(exponent + 1.0) / (2.0 * PI)", "normalisation"},
    {"blinn-phong", "(exponent + 8.0) / (8.0 * PI)", "(exponent + 2.0) / (2.0 * PI)", "Phong's normalisation"},
    {"light-vector", "eG += el.g * l;", "eG += el.r * l;", "channels crossed"},
    {"wrap-lighting", "(1.0 + cWrap)", "(1.0 + cWrap * cWrap)", "energy factor"},
    {"sphere-light-seed", "max(dot(n, l), 0.0)", "abs(dot(n, l))", "light from behind"},
    {"sphere-light-exact", "dot(n, toLight) / sqrt(d2)", "dot(n, normalize(toLight + n))", "wrong cosine"},
    {"irradiance-map", "(uv.y * (h - 1.0) + 0.5) / h", "uv.y", "rows as the environment's"},
    {"irradiance-cube", "u_envFromWorld * n", "n", "the environment's turn ignored"},
    {"sh-irradiance", "vec3(normal.z, normal.x, normal.y)", "normal", "SH axes not mapped"},
    {"hemisphere-exact", "float c = n.y;", "float c = n.z;", "Z-up seed axes"},
    {"hemisphere-sine", "PI * (a * sky + (1.0 - a) * ground)", "PI * a * sky + (1.0 - a) * ground", "the seed's missing pi"},
    {"ambient-cube", "n.y < 0.0 ? 3 : 2", "n.y < 0.0 ? 2 : 3", "faces swapped"},
    {"sh-basis", "vec3(normal.z, normal.x, normal.y)", "normal", "SH axes not mapped"},
    {"matcap", "0.5 - 0.5 * dot(n, y)", "0.5 + 0.5 * dot(n, y)", "image rows upside down"},
    {"constant-ambient", "PI * la", "la", "radiance for irradiance"},
    {"zh3", "(3.0 * t * t - 1.0)", "(3.0 * t * t)", "the zonal harmonic's constant term dropped"},
    {"l1-nonlinear", "(1.0 - a) * (p + 1.0) * pow(q, p)", "(1.0 - a) * pow(q, p)", "the lobe not normalised to its mean"},
    {"ambient-dice", "t >= 0.0 ? 2 * i : 2 * i + 1", "t >= 0.0 ? 2 * i + 1 : 2 * i", "each axis' two sides swapped"},
    {"spherical-gaussians", "(1.0 - exp(-2.0 * lambda))", "1.0", "the lobe's approximate integral 2 pi mu / lambda"},
    {"ggx", "alphaFromRoughness(u_roughness)", "u_roughness", "roughness used as alpha"},
    {"glossy-cube", "lobeChainLookup(u_envFromWorld * reflect(-s.view, s.normal)", "lobeChainLookup(u_envFromWorld * reflect(s.view, s.normal)",
     "the incident direction taken for the view's"},
    {"ltc", "ltcLookup(u_roughness, nv, dnf)", "transpose(ltcLookup(u_roughness, nv, dnf))", "M^-1 transposed"},
    {"representative-point", "vec3 r = 2.0 * dot(n, v) * n - v;", "vec3 r = 2.0 * dot(n, v) * n + v;", "the reflected ray with v's sign flipped"},
    {"polygon-light-exact", "if (entered && exited) sum += exactEdge(c, exitAt, entryAt, entryAt - exitAt, n, R2);", "",
     "the clipped polygon not closed along the horizon"},
    {"ltc-lobe", "abs(determinant(inv))", "1.0", "the transform's Jacobian |M^-1| left out"},
};

std::string realisticBug(const Technique& t, std::string text) {
  for (const Slip& s : kSlips) {
    if (t.name != s.technique) continue;
    const size_t at = text.find(s.from);
    REQUIRE_MESSAGE(at != std::string::npos, "mutation target not found in " << t.glsl << ": " << s.from);
    return text.replace(at, std::string(s.from).size(), s.to);
  }
  return scaled(text, "1.01");
}

TEST_CASE("pixel diff: every realistic slip names a technique") {
  for (const Slip& s : kSlips)
    CHECK_MESSAGE(std::any_of(techniques().begin(), techniques().end(), [&](const Technique& t) { return t.name == s.technique; }),
                  s.technique);
}

const Environment& cityEnv() {
  static const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  return env;
}

// The GL backends the branch cases run on: $SHADELAB_TEST_BACKENDS ("osmesa,egl" when unset;
// scripts/mutate.py narrows it to one for speed).
std::vector<std::string> testBackends() {
  const char* e = std::getenv("SHADELAB_TEST_BACKENDS");
  std::stringstream in(e && *e ? e : "osmesa,egl");
  std::vector<std::string> out;
  for (std::string b; std::getline(in, b, ',');)
    if (!b.empty()) out.push_back(b);
  return out;
}

// SHADELAB_TEST_PRINT_DIFFS=1 prints every branch's figures (to measure a tolerance's reason).
bool printDiffs() {
  const char* e = std::getenv("SHADELAB_TEST_PRINT_DIFFS");
  return e && *e && std::string(e) != "0";
}

// Every value a precompute hands to the shader is a uniform it declares, of the same type, and
// an array long enough (glUniform ignores a name the shader lacks, or a wrong type: silently 0).
void checkDeclared(const std::map<std::string, test::GlslUniform>& u, const Precomputed& pre) {
  auto declared = [&](const std::string& name, const std::string& type, size_t count) {
    const auto it = u.find(name);
    if (it == u.end()) {
      FAIL_CHECK("the precompute sets " << name << ", which the shader does not declare");
      return;
    }
    CHECK_MESSAGE(it->second.type == type, name << " is " << it->second.type << " in GLSL, " << type << " in C++");
    if (count) CHECK_MESSAGE(it->second.arrayLength >= int(count), name << "[" << it->second.arrayLength << "] gets " << count);
  };
  for (const auto& [n, v] : pre.floats) declared(n, "float", 0);
  for (const auto& [n, v] : pre.vec3s) declared(n, "vec3", 0);
  for (const auto& [n, v] : pre.vec3Arrays) declared(n, "vec3", v.size());
  for (const auto& [n, v] : pre.textures) declared(n, "sampler2D", 0);
  for (const auto& [n, v] : pre.cubes) declared(n, "samplerCube", 0);
}

// Every branch case of technique `index`: precomputed and rendered on the CPU once, then drawn
// on each backend (contexts made once per technique). A branch tolerance also has to catch the
// shader 1% off on its branch.
void checkBranches(size_t index) {
  const Technique& t = techniques().at(index);
  const Environment& env = cityEnv();
  std::vector<std::unique_ptr<GlRenderer>> gls;
  for (const std::string& b : testBackends()) gls.push_back(std::make_unique<GlRenderer>(b));
  REQUIRE(!gls.empty());
  gl::ShaderLoader loader = labShaderLoader();
  selectTechnique(loader, t);
  const auto uniforms = test::glslUniforms(loader.load("common/frame_fs.glsl", gl::Api::Gl33Core).text);
  const std::vector<test::BranchCase> cases = test::branchCases(t, uniforms.count("u_lightCount") > 0);
  PrecomputeCache precomputes;  // a chain made once for the defaults on three objects and each shading branch
  for (const test::BranchCase& c : cases) {
    RenderJob job = jobFor(t, sceneOf(c.object), env);
    job.width = kBranchWidth;
    job.height = kBranchHeight;
    job.params = c.params;
    if (c.hardLights) job.lights = test::shadedOf(t, test::hardLightRig());
    CAPTURE(c.label);  // before the precompute: a branch whose precompute throws is named
    const Precomputed& pre = precomputes.get(job).pre;
    checkDeclared(uniforms, pre);
    const Image cpu = renderCpu(job, pre);
    // The object's pixels (the mask every error figure uses): over the whole frame the
    // background, the same on both paths, dilutes the figure.
    const PixelMask object = surfaceMask(job);
    REQUIRE(object.count() > size_t(job.width * job.height / 10));
    const Tolerance& tol = t.toleranceFor(job.params);
    for (const auto& gl : gls) {
      CAPTURE(gl->description());
      const Image img = gl->render(job, pre);
      const DiffStats d = diffImages(img, cpu);
      // The object by the technique's tolerance, the environment behind it by the lookup's.
      const test::FrameVerdict v = test::judgeFrame(img, cpu, job, tol);
      const DiffStats& o = v.object;
      CAPTURE(o.relRmse);
      CAPTURE(o.outlierFraction);
      CAPTURE(o.p99Rel);
      CAPTURE(tol.reason);
      CAPTURE(v.why());
      CHECK(v.objectVerdict.accepted());
      CHECK(v.backgroundVerdict.accepted());
      if (printDiffs())
        MESSAGE(t.name << " " << c.label << " " << gl->description() << ": rel RMSE " << d.relRmse << ", outliers "
                       << d.outlierFraction << "; object " << o.relRmse << ", " << o.outlierFraction << ", p99 " << o.p99Rel << " (tolerance "
                       << tol.relRmse << ", " << tol.outlierFraction << ")");
    }
  }
  // Each branch tolerance bites on its own branch.
  for (const BranchTolerance& b : t.branchTolerances) {
    const ParamSpec* spec = t.param(b.param);
    REQUIRE_MESSAGE(spec, t.name << ": branch tolerance for unknown parameter " << b.param);
    bool found = false;
    for (const test::BranchCase& c : cases) {
      if (c.label != b.param + "=" + b.value) continue;
      found = true;
      RenderJob job = jobFor(t, sceneOf(c.object), env);
      job.width = kBranchWidth;
      job.height = kBranchHeight;
      job.params = c.params;
      const Precomputed& pre = precomputes.get(job).pre;
      const Image cpu = renderCpu(job, pre);
      GlRenderer& gl = *gls.front();
      gl.loader().setOverride(t.glsl, scaled(gl.loader().readFile(t.glsl), "1.01"));
      gl.clearPrograms();
      const PixelMask object = surfaceMask(job);
      const DiffStats d = diffImages(gl.render(job, pre), cpu, {.mask = &object});
      gl.loader().clearOverrides();
      gl.clearPrograms();
      CAPTURE(c.label);
      CAPTURE(d.relRmse);
      CHECK_FALSE(within(d, t.toleranceFor(job.params)));
    }
    CHECK_MESSAGE(found, t.name << ": branch tolerance " << b.param << "=" << b.value << " matches no branch case");
  }
}

// Technique `index`'s tolerance catches its shader 1% off and a realistic slip, on each backend
// (at the defaults on the sphere, 320x180).
void checkCatches(size_t index) {
  const Technique& t = techniques().at(index);
  const Environment& env = cityEnv();
  const RenderJob job = jobFor(t, kScenes[0], env);
  const Precomputed pre = precomputeFor(job);
  const Image cpu = renderCpu(job, pre);
  const PixelMask object = surfaceMask(job);
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    CAPTURE(backend);
    const std::string original = gl.loader().readFile(t.glsl);
    // The shader as it is passes: the catch below is the alteration's, not the rule's.
    CHECK(within(diffImages(gl.render(job, pre), cpu, {.mask = &object}), t.tolerance));
    for (const std::string& altered : {scaled(original, "1.01"), realisticBug(t, original)}) {
      gl.loader().setOverride(t.glsl, altered);
      gl.clearPrograms();
      const DiffStats d = diffImages(gl.render(job, pre), cpu, {.mask = &object});
      CAPTURE(d.relRmse);
      CAPTURE(d.outlierFraction);
      CHECK_FALSE(within(d, t.tolerance));
    }
  }
}

// One doctest (so one CTest) test per technique, named from the registry: a technique added
// later gets its test without an edit here. Test functions take no arguments, hence one
// template instance per registry index. Registered from main (tests/test_main.cpp), not at
// static initialisation, when the registry's own statics may not be made yet.
constexpr size_t kTechniqueSlots = 96;
template <size_t I>
void branchTest() { checkBranches(I); }
template <size_t I>
void catchesTest() { checkCatches(I); }
void tooManyTechniques() { FAIL("more techniques than tests/test_pixel_diff.cpp's kTechniqueSlots: raise it"); }

template <size_t... I>
int registerBranchTests(std::index_sequence<I...>) {
  static std::deque<std::string> names;  // doctest keeps the name's pointer
  using Fn = void (*)();
  const Fn branches[] = {&branchTest<I>...}, catches[] = {&catchesTest<I>...};
  auto add = [&](Fn f, std::string name) {
    names.push_back(std::move(name));
    doctest::detail::regTest(doctest::detail::TestCase(f, __FILE__, __LINE__, doctest_detail_test_suite_ns::getCurrentTestSuite()) *
                             names.back().c_str());
  };
  const std::vector<Technique>& ts = techniques();
  for (size_t i = 0; i < ts.size() && i < kTechniqueSlots; ++i) {
    add(branches[i], "pixel diff branches: " + ts[i].name + " - GPU vs CPU twin on every branch within its named tolerance");
    add(catches[i], "pixel diff tolerance: " + ts[i].name + " - catches a shader 1% off and a realistic slip");
  }
  if (ts.size() > kTechniqueSlots) add(&tooManyTechniques, "pixel diff branches: every technique has a test");
  return 0;
}
}  // namespace

namespace shadelab::test {
void registerBranchTests() { ::registerBranchTests(std::make_index_sequence<kTechniqueSlots>{}); }
}  // namespace shadelab::test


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

TEST_CASE("pixel diff: the one rule fails a systematic 1e-3 error in a dim region that the old rule let pass") {
  // Lambert under the default rig on the sphere: the pixels of the dimmest fifth of the object
  // (the terminator, the ambient side) made 1e-3 too bright in the shader.
  const Technique& t = findTechnique("lambert");
  const RenderJob job = jobFor(t, kScenes[0], cityEnv());
  const Image cpu = renderCpu(job, {});
  const PixelMask object = surfaceMask(job);
  std::vector<float> sums;
  for (size_t i = 0; i < cpu.pixels.size(); ++i)
    if (object.on[i]) sums.push_back(cpu.pixels[i].r + cpu.pixels[i].g + cpu.pixels[i].b);
  std::nth_element(sums.begin(), sums.begin() + sums.size() / 5, sums.end());
  const float dim = sums[sums.size() / 5];
  GlRenderer gl("osmesa");
  const std::string original = gl.loader().readFile(t.glsl);
  std::string text = original;
  const std::string sig = "vec3 shade(Surface s)";
  text.replace(text.find(sig), sig.size(), "vec3 shade_unaltered(Surface s)");
  text += "\nvec3 shade(Surface s) { vec3 c = shade_unaltered(s); return c.r + c.g + c.b < " + std::to_string(dim) +
          " ? c * 1.001 : c; }\n";
  const DiffStats before = diffImages(gl.render(job, {}), cpu, {.mask = &object});
  gl.loader().setOverride(t.glsl, text);
  gl.clearPrograms();
  const DiffStats d = diffImages(gl.render(job, {}), cpu, {.mask = &object});
  CAPTURE(d.relRmse);
  CAPTURE(d.p99Rel);
  CHECK(within(before, t.tolerance));    // the shader as it is passes
  CHECK(withinWithoutP99(d, t.tolerance));  // the old rule let the slip pass ...
  CHECK_FALSE(within(d, t.tolerance));      // ... the one rule fails it
  CHECK(t.tolerance.accepts(d).why().find("p99 rel") != std::string::npos);
}

TEST_CASE("pixel diff: branch cases cover each sweep value - choice - flag and enum-like integer") {
  Technique t;
  t.name = "synthetic";
  t.params = {ParamSpec::integer("size", 64, 4, 2048, "texels", "").sweeping({32, 64, 128}),
              ParamSpec::choice("map", {"a", "b", "c"}, 1, ""), ParamSpec::flag("on", true, ""),
              ParamSpec::integer("method", 2, 0, 2, "", ""), ParamSpec::real("gain", 1, 0, 10, "", "")};
  std::vector<std::string> labels;
  for (const test::BranchCase& c : test::branchCases(t)) labels.push_back(c.label);
  const std::vector<std::string> expected = {"defaults on sphere", "defaults on plane", "defaults on torus",
                                             "size=32", "size=128", "map=a", "map=c", "on=false", "method=0", "method=1",
                                             "gain=0", "gain=10"};
  CHECK(labels == expected);
  // Each case varies one parameter from the defaults.
  const test::BranchCase c = test::branchCases(t)[5];
  CHECK(c.params.integer("map") == 0);
  CHECK(c.params.integer("size") == 64);
  CHECK(c.object == ObjectKind::Sphere);

  const Tolerance base{1e-3f, 1e-3f, "base"}, box{2e-3f, 1e-3f, "box"};
  t.tolerance = base;
  t.branchTolerances = {{"map", "c", box}};
  ParamValues v(t.params);
  CHECK(t.toleranceFor(v).reason == base.reason);
  v.set("map", 2);
  CHECK(t.toleranceFor(v).reason == box.reason);
  v.set("map", 0);
  CHECK(t.toleranceFor(v).reason == base.reason);
}
