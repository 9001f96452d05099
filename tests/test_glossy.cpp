// Glossy prefiltered chains (src/glossy/): energy, the brute-force reference against closed
// forms, the fast prefilter against brute force, seams with and without the cross-face fix, and
// GPU against CPU at glossiness values other than the registry default.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "frame_check.h"
#include "core/conventions.h"
#include "core/diff.h"
#include "core/rgb9e5.h"
#include "glossy/lobe_chain.h"
#include "glossy/prefilter.h"
#include "helpers.h"
#include "mapping/maps.h"
#include "render/frame.h"
#include "render/gl_renderer.h"
#include "render/cpu_renderer.h"
#include "technique/registry.h"

using namespace shadelab;
using glossy::Lobe;

namespace {

// The default object (the unit sphere at the origin) from a little above its equator.
const Camera kSphereView{{0, 0.6f, 3.2f}, {0, 0, 0}, 45};

Image constantEnv(int h, float value) { return Image(2 * h, h, glm::vec3(value)); }

// Mean of cos theta under the normalised Phong lobe cos^e over the hemisphere: (e+1)/(e+2).
glm::dvec3 phongOfDirectionEnv(glm::dvec3 r, double e) { return r * (e + 1) / (e + 2) + glm::dvec3(2.0); }

CubeTexture boxCube(const Image& equirect, int n) {
  const mapping::MapImage src = mapping::makeMapImage(mapping::findMap("equirect"), equirect, "test");
  return CubeTexture::fromFaceList(mapping::resample(src, mapping::findMap("cube"), 6 * n, n), true);
}

// city at 256x128, as brute-force texels and as a map to resample: the chain-against-brute-force
// tests' source (small, so that 256 brute-force lookups an exponent stay quick).
struct SmallCity {
  Image small = boxResize(loadEnvironment(test::mediaPath("world/city.exr"), 0, 0).map.levels[0], 256, 128);
  glossy::Source src = glossy::equirectSource(small);
  mapping::MapImage map = mapping::makeMapImage(mapping::findMap("equirect"), small, "city");
  // Its n x n cube faces, with or without a mip chain.
  CubeTexture cube(int n, bool mips) const {
    return CubeTexture::fromFaceList(mapping::resample(map, mapping::findMap("cube"), 6 * n, n), mips);
  }
};

// Direction q of 256 on a golden-angle spiral, even over the sphere.
glm::vec3 spiralDirection(int q) {
  const float z = 1.0f - (q + 0.5f) / 128.0f, r = std::sqrt(1.0f - z * z), phi = 2.39996323f * q;
  return {r * std::cos(phi), z, r * std::sin(phi)};
}

}  // namespace

TEST_CASE("glossy: white furnace - a constant environment stays constant at every level (1e-4)") {
  const CubeTexture box = boxCube(constantEnv(64, 0.7f), 32);
  for (Lobe lobe : {Lobe::Gauss, Lobe::Phong})
    for (bool seamFix : {true, false}) {
      const glossy::ChainSpec s{32, 6, lobe, 1.0, seamFix};
      const CubeTexture chain = glossy::prefilterFast(box, s);
      double worst = 0;
      for (int k = 0; k < s.levels; ++k)
        for (int f = 0; f < 6; ++f)
          for (const glm::vec3& p : chain.faces[f].levels[k].pixels) worst = std::max(worst, double(std::abs(p.x - 0.7f)) / 0.7);
      CAPTURE(glossy::lobeName(lobe));
      CAPTURE(seamFix);
      CHECK(worst < 1e-4);
    }
  // The lat-long and dual paraboloid chains too.
  for (const char* m : {"equirect", "paraboloid"}) {
    const mapping::MapSpec& map = mapping::findMap(m);
    const Texture2D chain = glossy::prefilterMap(box, {32, 6, Lobe::Phong, 1.0, true}, map, Image(64, 32, glm::vec3(0.7f)));
    double worst = 0;
    for (const Image& l : chain.levels)
      for (const glm::vec3& p : l.pixels) worst = std::max(worst, double(std::abs(p.x - 0.7f)) / 0.7);
    CAPTURE(m);
    CHECK(chain.levels.size() == 6);
    CHECK(chain.levels[5].width == 2);
    CHECK(worst < 1e-4);
  }
  // And through the technique at exponents between and beyond the levels.
  // The accurate chain stores RGB9_E5, whose 9-bit mantissa holds 0.7 to within 2^-10 relative.
  const Technique& t = findTechnique("glossy-cube");
  const Environment env = makeEnvironment(constantEnv(64, 0.7f), 0, 0, "furnace");
  for (const auto& [chain, tolerance] : {std::pair{1, 1e-4}, std::pair{0, 1e-3}}) {
    ParamValues p(t.params);
    p.set("chain", chain);
    p.set("size", 32);
    p.set("levels", 6);
    const Precomputed pre = t.precompute(env, p);
    for (float e : {1.0f, 3.0f, 50.0f, 700.0f, 1e5f}) {
      p.set("exponent", e);
      Surface s{};
      s.normal = glm::normalize(glm::vec3(0.3f, 0.8f, -0.2f));
      s.view = glm::vec3(0, 0, 1);
      CAPTURE(chain);
      CAPTURE(e);
      CHECK(t.cpu(ShadeInputs{p, pre, env})(s).y == doctest::Approx(0.7).epsilon(tolerance));
    }
  }
}

TEST_CASE("glossy: the brute-force reference matches the closed form for L(d) = d + 2 (Phong)") {
  const glossy::Source src = glossy::equirectSource(test::directionImage(256));
  for (double e : {1.0, 8.0, 64.0, 512.0})
    for (glm::dvec3 r : {glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, -2, 0.5)), glm::dvec3(0, 0, -1)}) {
      const glm::dvec3 got = glossy::bruteForce(src, r, Lobe::Phong, e), want = phongOfDirectionEnv(r, e);
      CAPTURE(e);
      CHECK(glm::length(got - want) < 2e-3);  // midpoint quadrature over 0.7 degree texels
    }
  // Gauss: symmetric about r, so the mean lies along r and is below 1 + 2.
  const glm::dvec3 r = glm::normalize(glm::dvec3(1, 1, 1));
  const glm::dvec3 g = glossy::bruteForce(src, r, Lobe::Gauss, 16.0) - glm::dvec3(2.0);
  CHECK(glm::length(glm::cross(g, r)) < 1e-3);
  CHECK(glm::dot(g, r) < 1.0);
  CHECK(glm::dot(g, r) > 0.9);
}

TEST_CASE("glossy: lod mapping is exact at the levels' exponents") {
  const glossy::ChainSpec s{128, 7, Lobe::Phong, 1.0, true};
  const float e1 = float(glossy::levelExponent(s, 1));
  for (int k = 1; k < s.levels; ++k)
    CHECK(glossy::lodForExponent(float(glossy::levelExponent(s, k)), e1, 6.0f) == doctest::Approx(k).epsilon(1e-5));
  CHECK(glossy::lodForExponent(1e9f, e1, 6.0f) == 0.0f);
  CHECK(glossy::lodForExponent(1e-3f, e1, 6.0f) == 6.0f);
}

TEST_CASE("glossy: the fast prefilter against brute force on analytic and real environments") {
  struct Case {
    const char* name;
    Image env;
    Lobe lobe;
    double limit;  // relative RMSE pooled over levels 1..5 (measured: see the CHECK's capture)
  };
  Case cases[] = {{"direction env, phong", test::directionImage(128), Lobe::Phong, 2e-3},
                  {"direction env, gauss", test::directionImage(128), Lobe::Gauss, 2e-3},
                  {"city, phong", readImage(test::mediaPath("world/city.exr")), Lobe::Phong, 0.01}};
  for (Case& c : cases) {
    const glossy::ChainSpec s{64, 6, c.lobe, 2.0, true};
    const CubeTexture chain = glossy::prefilterFast(boxCube(c.env, 64), s);
    const double err = glossy::pooledRelRmse(chain, glossy::equirectSource(c.env), s, 150);
    MESSAGE(std::string(c.name) << ": fast vs brute force rel RMSE " << err);
    CAPTURE(c.name);
    CHECK(err < c.limit);
  }
}

TEST_CASE("glossy: seams - face-edge error with the cross-face fix and without it") {
  // Against the closed form for L(d) = d + 2: clipping the lobe at a face edge pulls the mean
  // into the face, so without the fix the edge texels are wrong; with it they are as good as
  // the face centres.
  const Image env = test::directionImage(128);
  const CubeTexture box = boxCube(env, 64);
  double edgeErr[2] = {0, 0};
  for (bool seamFix : {true, false}) {
    const glossy::ChainSpec s{64, 6, Lobe::Phong, 2.0, seamFix};
    const CubeTexture chain = glossy::prefilterFast(box, s);
    double se = 0;
    int count = 0;
    for (int k = 2; k < s.levels; ++k) {
      const int n = 64 >> k;
      for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; i += (j == 0 || j == n - 1) ? 1 : n - 1) {  // the border ring
            const glm::dvec3 want = phongOfDirectionEnv(glossy::texelDir(f, i, j, n), glossy::levelExponent(s, k));
            const glm::dvec3 d = glm::dvec3(chain.faces[f].levels[k].at(i, j)) - want;
            se += glm::dot(d, d) / glm::dot(want, want);
            ++count;
          }
    }
    edgeErr[seamFix ? 0 : 1] = std::sqrt(se / count);
  }
  MESSAGE("face-edge rel RMS error, levels 2-5: with the fix " << edgeErr[0] << ", without " << edgeErr[1]);
  CHECK(edgeErr[0] < 3e-3);
  CHECK(edgeErr[1] > 5 * edgeErr[0]);
}

TEST_CASE("glossy: the box mip chain (sampling = box-mip) is far from the reference - the prefiltered one is close") {
  const Technique& t = findTechnique("glossy-cube");
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  ParamValues p(t.params);
  p.set("chain", 1);  // the seed's
  p.set("size", 64);
  p.set("levels", 6);
  p.set("top_exponent", 2.0f);
  p.set("exponent", 32.0f);  // exactly level 3
  double err[2];
  for (int sampling : {0, 1}) {
    p.set("sampling", sampling);
    const Precomputed pre = t.precompute(env, p);
    const CpuShader fast = t.cpu(ShadeInputs{p, pre, env}), ref = t.reference(ShadeInputs{p, pre, env});
    double se = 0, sr = 0;
    for (int q = 0; q < 64; ++q) {
      Surface s{};
      const float a = 0.7f * q, z = 1.0f - 2.0f * (q + 0.5f) / 64;
      s.normal = glm::normalize(glm::vec3(std::cos(a) * std::sqrt(1 - z * z), z, std::sin(a) * std::sqrt(1 - z * z)));
      s.view = s.normal;
      const glm::vec3 d = fast(s) - ref(s), w = ref(s);
      se += glm::dot(d, d);
      sr += glm::dot(w, w);
    }
    err[sampling] = std::sqrt(se / sr);
  }
  MESSAGE("city, e = 32, vs reference: prefiltered " << err[0] << ", box mips " << err[1]);
  CHECK(err[0] < 0.03);
  CHECK(err[1] > 2 * err[0]);
}

TEST_CASE("glossy: GPU against CPU at several glossiness values - both lobes - without the seam fix") {
  const Technique& t = findTechnique("glossy-cube");
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  struct Setting {
    float exponent;
    int lobe;
    bool seamFix;
    int sampling, chain;
  };
  const Setting settings[] = {{1.5f, 1, true, 0, 1}, {10, 1, true, 0, 1}, {300, 0, true, 0, 1}, {5000, 1, false, 0, 1},
                              {40, 0, true, 1, 1},   {1.2f, 1, true, 0, 0}, {90, 1, true, 0, 0},  {800, 1, true, 0, 0},
                              {3000, 0, false, 0, 0}};
  // One precompute per chain, lobe, seam fix and sampling, shared by both backends and every
  // exponent (a shading parameter): the accurate chain's takes about a minute here.
  std::map<std::tuple<int, int, bool, int>, Precomputed> pres;
  for (const char* backend : {"osmesa", "egl"}) {
    GlRenderer gl(backend);
    for (const Setting& st : settings) {
      RenderJob job = test::defaultsJob(t, env, kSphereView, 240, 135);
      job.params.set("exponent", st.exponent);
      job.params.set("lobe", st.lobe);
      job.params.set("seam_fix", st.seamFix);
      job.params.set("sampling", st.sampling);
      job.params.set("chain", st.chain);
      const auto key = std::tuple{st.chain, st.lobe, st.seamFix, st.sampling};
      if (!pres.count(key)) pres.emplace(key, precomputeFor(job));
      const Precomputed& pre = pres.at(key);
      const test::FrameVerdict v = test::judgeFrame(gl.render(job, pre), renderCpu(job, pre), job, t.toleranceFor(job.params));
      CAPTURE(backend);
      CAPTURE(st.exponent);
      CAPTURE(st.chain);
      CAPTURE(v.why());
      CHECK(v.accepted());
    }
  }
}

TEST_CASE("glossy: RGB9_E5 round trip - GL's encoding of EXT_texture_shared_exponent") {
  CHECK(decodeRgb9e5(encodeRgb9e5({1.0f, 0.5f, 0.25f})) == glm::vec3(1.0f, 0.5f, 0.25f));  // exact powers of two
  CHECK(encodeRgb9e5({0, 0, 0}) == encodeRgb9e5({-1.0f, std::nanf(""), 0.0f}));          // NaN and negatives to 0
  CHECK(decodeRgb9e5(encodeRgb9e5({1e9f, 0, 0})).r == kRgb9e5Max);                      // clamped to the range
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-12.0f, 15.0f);
  double worst = 0;
  for (int q = 0; q < 10000; ++q) {
    const glm::vec3 c(std::exp2(u(rng)), std::exp2(u(rng)), std::exp2(u(rng)));
    const glm::vec3 d = quantiseRgb9e5(c);
    const float m = std::max({c.r, c.g, c.b});
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::abs(d[k] - c[k]) / m));
    CHECK(quantiseRgb9e5(d) == d);  // the decoded values are representable
  }
  MESSAGE("worst RGB9_E5 error relative to the largest channel: " << worst);
  CHECK(worst <= 1.01 / 512);  // half a unit of a 9-bit mantissa whose top bit is set; 1% for float rounding at the exponent's edge
}

TEST_CASE("glossy: the accurate chain's lookup against brute force on city - the seed chain's far worse") {
  // At 32^2 faces and exponents up to 64 (a quick test); `shadelab bench glossy` measures the
  // shipped sizes. Exponents between lobes (3, 45) and on them (1, 16).
  const SmallCity city;
  glossy::LobeChainSpec s;
  s.size = 32, s.topExponent = 64;
  s.wideFrom = 4;
  const auto cube = [&](int n) { return city.cube(n, false); };
  const glossy::LobeChain chain = glossy::prefilterLobeChain(cube, cube(32), s);
  const glossy::ChainSpec seedSpec{32, 4, Lobe::Phong, 1.0, true};
  const CubeTexture seed = glossy::prefilterFast(city.cube(32, true), seedSpec);
  for (float e : {1.0f, 3.0f, 16.0f, 45.0f}) {
    std::vector<glm::vec3> got, gotSeed;
    std::vector<glm::dvec3> want;
    for (int q = 0; q < 256; ++q) {
      const glm::vec3 d = spiralDirection(q);
      got.push_back(glossy::lobeChainLookup(chain, d, e));
      gotSeed.push_back(seed.sampleLod(d, glossy::lodForExponent(e, float(glossy::levelExponent(seedSpec, 1)), 3.0f)));
      want.push_back(glossy::bruteForce(city.src, glm::dvec3(d), Lobe::Phong, e));
    }
    const double a = diffValues(got, want).relRmse, b = diffValues(gotSeed, want).relRmse;
    CAPTURE(e);
    MESSAGE("e " << e << ": accurate " << a << ", seed " << b);
    CHECK(a < 0.01);
    CHECK(b > 2 * a);
  }
}

TEST_CASE("glossy: the tile filter's builds give the same texels to the bit - sharp and split and wide and whole-sphere lobes") {
  // Odd faces (spare lanes), a lobe split into two tiers, one without the seam fix, and lobes
  // whose cone covers the hemisphere or the sphere: every build against the baseline's 2 x 2 tiles.
  const SmallCity city;
  const CubeTexture box = city.cube(32, false);
  const std::vector<int> builds = glossy::tileFilterBuilds();
  MESSAGE("tile filter builds on this CPU (lanes): " << builds.size() << ", the first " << builds.front());
  REQUIRE(builds.back() == 4);
  struct Case {
    Lobe lobe;
    double e;
    int n;
    bool seamFix;
    double inner;
  };
  for (const Case c : {Case{Lobe::Phong, 256, 31, true, 2.5}, Case{Lobe::Gauss, 64, 29, true, 0}, Case{Lobe::Phong, 90, 17, false, 2.5},
                       Case{Lobe::Phong, 2, 7, true, 0}, Case{Lobe::Gauss, 1, 5, true, 0}}) {
    const std::vector<Image> base = glossy::prefilterLobeBuild(4, box, c.lobe, c.e, c.n, c.seamFix, 4, c.inner);
    for (int lanes : builds) {
      const std::vector<Image> got = glossy::prefilterLobeBuild(lanes, box, c.lobe, c.e, c.n, c.seamFix, 4, c.inner);
      int differ = 0;
      for (int f = 0; f < 6; ++f)
        for (size_t k = 0; k < base[size_t(f)].pixels.size(); ++k) differ += got[size_t(f)].pixels[k] != base[size_t(f)].pixels[k];
      CAPTURE(lanes);
      CAPTURE(c.e);
      CHECK(differ == 0);
    }
  }
  CHECK_THROWS_AS(glossy::prefilterLobeBuild(5, box, Lobe::Phong, 64, 8, true, 4), Error);
}

TEST_CASE("glossy: the accurate map chains' lookups against brute force on city - the seed map chains far worse") {
  // At size 32 and exponents up to 64 (a quick test), both layouts; `shadelab bench glossy`
  // measures the shipped sizes. Exponents between lobes (3, 45) and on them (1, 16).
  const SmallCity city;
  const auto cube = [&](int n) { return city.cube(n, false); };
  for (const std::string layout : {"equirect", "paraboloid"}) {
    const mapping::MapSpec& m = mapping::findMap(layout);
    glossy::LobeChainSpec s;
    s.size = 32, s.topExponent = 64, s.wideFrom = 4, s.map = &m;
    s.texelsPerSigma = glossy::kMapTexelsPerSigma, s.wideTexelsPerSigma = glossy::kMapWideTexelsPerSigma;
    const glossy::LobeChain chain = glossy::prefilterLobeMapChain(cube, mapping::resample(city.map, m, 64, 32), s);
    const glossy::ChainSpec seedSpec{32, 4, Lobe::Phong, 1.0, true};
    const Texture2D seed = glossy::prefilterMap(city.cube(32, true), seedSpec, m, mapping::resample(city.map, m, 64, 32));
    for (float e : {1.0f, 3.0f, 16.0f, 45.0f}) {
      std::vector<glm::vec3> got, gotSeed;
      std::vector<glm::dvec3> want;
      for (int q = 0; q < 256; ++q) {
        const glm::vec3 d = spiralDirection(q);
        got.push_back(glossy::lobeMapLookup(chain, m, d, e));
        gotSeed.push_back(seed.sampleLod(m.dirToUv(d), glossy::lodForExponent(e, float(glossy::levelExponent(seedSpec, 1)), 3.0f)));
        want.push_back(glossy::bruteForce(city.src, glm::dvec3(d), Lobe::Phong, e));
      }
      const double a = diffValues(got, want).relRmse, b = diffValues(gotSeed, want).relRmse;
      CAPTURE(layout);
      CAPTURE(e);
      MESSAGE(layout << " e " << e << ": accurate " << a << ", seed " << b);
      CHECK(a < 0.01);
      CHECK(b > 2 * a);
    }
  }
}

TEST_CASE("glossy: Catmull-Rom taps on a lat-long continue across the poles - clamping there errs") {
  // L(d) = 2 + d.x (smooth over the sphere) at the texel centres of a 64 x 32 lat-long, read near
  // the poles away from the u seam. Across the pole the row continues half a turn round; a
  // clamped row reads the pole row's value over its last half texel instead.
  const mapping::MapSpec& m = mapping::findMap("equirect");
  Texture2D t;
  t.wrapS = Wrap::Repeat, t.wrapT = Wrap::ClampToEdge;
  Image img(64, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      glm::vec3 d;
      m.uvToDir({(x + 0.5f) / 64, (y + 0.5f) / 32}, d);
      img.at(x, y) = glm::vec3(2.0f + d.x);
    }
  t.levels.push_back(img);
  Texture2D clamped = t;
  clamped.wrapS = Wrap::ClampToEdge;
  double worst = 0, worstClamped = 0;
  for (float v : {0.002f, 0.01f, 0.99f, 0.998f})
    for (float u = 0.3f; u < 0.7f; u += 0.05f) {
      glm::vec3 d;
      m.uvToDir({u, v}, d);
      const double want = 2.0 + d.x;
      worst = std::max(worst, std::abs(double(glossy::catmullRomTap(t, 0, {u, v}).x) - want));
      worstClamped = std::max(worstClamped, std::abs(double(glossy::catmullRomTap(clamped, 0, {u, v}).x) - want));
    }
  MESSAGE("worst error near the poles: across them " << worst << ", clamped " << worstClamped);
  CHECK(worst < 1e-4);  // the cubic's error scale on 32 rows: (pi / 32)^4 = 9e-5
  CHECK(worstClamped > 100 * worst);
}

TEST_CASE("glossy: a lat-long's widest texel is pi / n across (mapTexelWidth)") {
  CHECK(glossy::mapTexelWidth(mapping::findMap("equirect")) == doctest::Approx(conv::kPiD).epsilon(1e-3));
  // The dual paraboloid's centre texels: 2 / n of uv at 2 radians a unit of uv.
  CHECK(glossy::mapTexelWidth(mapping::findMap("paraboloid")) == doctest::Approx(4.0).epsilon(2e-3));
}

TEST_CASE("glossy: GPU against CPU for the accurate map chains at several glossiness values") {
  // Exponents above the top lobe (the mirror blend), among the sharp lobes, and among the wide.
  const Technique& t = findTechnique("glossy-map");
  const Environment env = loadEnvironment(test::mediaPath("world/city.exr"), 30.0f, 0.0f);
  for (const std::string layout : {"equirect", "paraboloid"}) {
    RenderJob job = test::defaultsJob(t, env, kSphereView, 160, 90);
    job.params.set("map", layout == "equirect" ? 0 : 1);
    job.params.set("chain", 0);
    job.params.set("size", 64);
    const Precomputed pre = precomputeFor(job);
    for (const std::string backend : {"osmesa", "egl"}) {
      GlRenderer gl(backend);
      for (float e : {1.5f, 10.0f, 300.0f, 5000.0f}) {
        job.params.set("exponent", e);
        const test::FrameVerdict v = test::judgeFrame(gl.render(job, pre), renderCpu(job, pre), job, t.toleranceFor(job.params));
        CAPTURE(layout);
        CAPTURE(backend);
        CAPTURE(e);
        CAPTURE(v.why());
        CHECK(v.accepted());
      }
    }
  }
}
