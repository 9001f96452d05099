// Every environment map: round trip, texel solid angles summing to 4 pi, the uniformity
// figures the issue names, finite lookups everywhere the maps are weak, and conversion.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "helpers.h"
#include "mapping/cubemap.h"
#include "mapping/equirect.h"
#include "mapping/isocube.h"
#include "mapping/maps.h"
#include "mapping/sphere2d.h"
#include "scene/environment.h"
#include "core/conventions.h"

using namespace shadelab;

// Dense directions plus every place a map is weak: poles, the phi = +-pi seam, cube face edges
// and corners, r_z = -1 for the paraboloid, the sphere map's back direction.
static std::vector<glm::vec3> stressDirections() {
  std::vector<glm::vec3> d = {{0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0},
                              {1e-7f, 0, 1}, {-1e-7f, 0, 1}, {0, 1, 1e-7f}, {1e-8f, -1, 0}};
  for (int a = -1; a <= 1; a += 2)
    for (int b = -1; b <= 1; b += 2)
      for (int c = -1; c <= 1; c += 2) d.push_back(glm::normalize(glm::vec3(a, b, c)));  // corners
  for (int k = 0; k < 200; ++k) {  // cube edges
    const float t = -1.0f + 2.0f * k / 199.0f;
    for (glm::vec3 e : {glm::vec3(1, 1, t), glm::vec3(1, t, 1), glm::vec3(t, 1, 1), glm::vec3(-1, t, -1), glm::vec3(t, -1, -1)})
      d.push_back(glm::normalize(e));
  }
  std::mt19937 rng(11);
  std::normal_distribution<float> g;
  for (int k = 0; k < 20000; ++k) d.push_back(glm::normalize(glm::vec3(g(rng), g(rng), g(rng))));
  return d;
}

TEST_CASE("maps: no NaN or Inf from any lookup - weak places included") {
  const auto dirs = stressDirections();
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    CAPTURE(m.name);
    size_t bad = 0;
    for (const glm::vec3& d : dirs) {
      const glm::vec2 uv = m.dirToUv(d);
      glm::vec3 back;
      m.uvToDir(uv, back);
      if (!std::isfinite(uv.x) || !std::isfinite(uv.y) || !std::isfinite(back.x) || !std::isfinite(back.y) ||
          !std::isfinite(back.z) || uv.x < 0 || uv.x > 1 || uv.y < 0 || uv.y > 1)
        ++bad;
    }
    CHECK(bad == 0);
  }
}

TEST_CASE("maps: direction -> uv -> direction round trip < 1e-5 for every map") {
  const auto dirs = stressDirections();
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    CAPTURE(m.name);
    float worst = 0;
    size_t worstAt = 0;
    for (size_t k = 0; k < dirs.size(); ++k) {
      const glm::vec3& d = dirs[k];
      // The sphere and angular maps' rim is one direction spread over a circle: skip its 1e-3 neighbourhood.
      if ((m.name == "spheremap") && d.z < -0.999f) continue;
      if ((m.name == "angular") && d.z < -0.99999f) continue;
      glm::vec3 back;
      m.uvToDir(m.dirToUv(d), back);
      const float e = glm::length(back - d);
      if (e > worst) worst = e, worstAt = k;
    }
    CAPTURE(dirs[worstAt].x);
    CAPTURE(dirs[worstAt].y);
    CAPTURE(dirs[worstAt].z);
    CHECK(worst < 1e-5f);
  }
}

TEST_CASE("maps: texel solid angles sum to 4 pi (valid area only) - analytic = quadrature") {
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    CAPTURE(m.name);
    const int n = 48;
    const int w = m.aspectW * n, h = m.aspectH * n;
    const mapping::Uniformity u = mapping::uniformity(m, w, h);
    CHECK(u.totalSolidAngle == doctest::Approx(4 * conv::kPiD).epsilon(1e-4));
    if (m.texelSolidAngle)  // the closed form agrees with the Jacobian quadrature inside the map
      for (auto [i, j] : {std::pair{w / 3, h / 3}, std::pair{w / 2 + 1, h / 5}, std::pair{1, h / 2}})
        CHECK(m.texelSolidAngle(i, j, w, h) == doctest::Approx(mapping::numericTexelSolidAngle(m, i, j, w, h)).epsilon(1e-3));
  }
}

TEST_CASE("maps: uniformity: cube 3 sqrt 3 centre/corner - isocube and sinusoidal equal area") {
  const int n = 256;
  // Cube: the ratio of the centre texel to the corner texel tends to 3 sqrt 3.
  const double ratio = mapping::cubeTexelSolidAngle(n / 2, n / 2, n) / mapping::cubeTexelSolidAngle(0, 0, n);
  CHECK(ratio == doctest::Approx(3 * std::sqrt(3.0)).epsilon(2e-2));
  CHECK(mapping::uniformity(mapping::findMap("isocube"), 6 * 32, 32).ratio == doctest::Approx(1.0));
  CHECK(mapping::numericTexelSolidAngle(mapping::findMap("isocube"), 3, 5, 6 * 32, 32) ==
        doctest::Approx(4 * conv::kPiD / (6 * 32 * 32)).epsilon(1e-4));
  // Sinusoidal: every texel fully inside the valid area subtends the same solid angle.
  const mapping::MapSpec& s = mapping::findMap("sinusoidal");
  CHECK(s.texelSolidAngle(100, 64, 256, 128) == doctest::Approx(s.texelSolidAngle(128, 10, 256, 128)).epsilon(1e-9));
  CHECK(mapping::uniformity(s, 256, 128).usedFraction == doctest::Approx(2.0 / conv::kPiD).epsilon(3e-2));
  CHECK(mapping::uniformity(mapping::findMap("octahedral-ea"), 64, 64).ratio == doctest::Approx(1.0));
}

TEST_CASE("maps: a map marked equal-area has the same Jacobian everywhere - resample averages its samples") {
  // The Jacobian |d dir/du x d dir/dv| by central differences in float: its noise at this step.
  constexpr double kJacobianNoise = 2e-3;
  // uniformity() sums float texel solid angles at 32 texels a unit: its ratio's rounding.
  constexpr double kUniformityNoise = 1e-4;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u01(0.02f, 0.98f);
  int marked = 0;
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    CAPTURE(m.name);
    const mapping::Uniformity un = mapping::uniformity(m, m.aspectW * 32, m.aspectH * 32);
    if (!m.equalArea) continue;
    ++marked;
    CHECK(un.ratio == doctest::Approx(1.0).epsilon(kUniformityNoise));
    std::vector<double> jac;
    for (int k = 0; k < 400; ++k) {
      const glm::vec2 uv(u01(rng), u01(rng));
      const float e = 1e-3f;
      glm::vec3 d, x0, x1, y0, y1;
      if (!m.uvToDir(uv, d) || !m.uvToDir(uv - glm::vec2(e, 0), x0) || !m.uvToDir(uv + glm::vec2(e, 0), x1) ||
          !m.uvToDir(uv - glm::vec2(0, e), y0) || !m.uvToDir(uv + glm::vec2(0, e), y1))
        continue;
      // Skip samples whose differences straddle a face edge (a cube strip's faces) or an octant's
      // fold (a square map's axes and its diamond |u| + |v| = 1/2): a kink, not the Jacobian.
      const float face = m.aspectW > 1 ? uv.x * m.aspectW : 0.5f;
      if (std::abs(face - std::round(face)) < 2 * e * m.aspectW) continue;
      const float cu = std::abs(uv.x - 0.5f), cv = std::abs(uv.y - 0.5f);
      if (m.aspectW == m.aspectH && (cu < 2 * e || cv < 2 * e || std::abs(cu + cv - 0.5f) < 2 * e)) continue;
      jac.push_back(glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0))));
    }
    REQUIRE(jac.size() > 300);
    double mean = 0;
    for (double j : jac) mean += j / jac.size();
    for (double j : jac) CHECK(j == doctest::Approx(mean).epsilon(kJacobianNoise));
  }
  CHECK(marked == 2);  // isocube, octahedral-ea
}

TEST_CASE("maps: isocube warp is exactly equal-area and inverts") {
  for (float x : {-0.9f, -0.3f, 0.0f, 0.4f, 1.0f})
    for (float y : {-1.0f, -0.2f, 0.5f, 0.95f}) {
      const glm::vec2 w = mapping::isocubeWarp({x, y});
      const glm::vec2 back = mapping::isocubeUnwarp(w);
      CHECK(back.x == doctest::Approx(x).epsilon(1e-5));
      CHECK(back.y == doctest::Approx(y).epsilon(1e-5));
    }
  CHECK(mapping::isocubeWarp({1, 1}).x == doctest::Approx(1.0f));  // face edges stay edges
  CHECK(mapping::isocubeWarp({1, 1}).y == doctest::Approx(1.0f));
}

TEST_CASE("maps: cube faces follow GL's table") {
  CHECK(cubeDirToFace({1, 0, 0}).face == 0);
  CHECK(cubeDirToFace({0, -1, 0}).face == 3);
  CHECK(cubeDirToFace({0, 0, -1}).face == 5);
  // +X face: s grows towards -Z, t towards -Y (the top row is +Y).
  CHECK(cubeDirToFace(glm::normalize(glm::vec3(1, 0, -0.5f))).st.x > 0.5f);
  CHECK(cubeDirToFace(glm::normalize(glm::vec3(1, 0.5f, 0))).st.y < 0.5f);
}

TEST_CASE("maps: convert between every pair and back stays close to the source") {
  // Smooth source: converting through any map and back must come out within a few 1e-3 of it.
  Image src(256, 128);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) {
      const glm::vec3 d = mapping::equirectUvToDir({(x + 0.5f) / 256, (y + 0.5f) / 128});
      src.at(x, y) = glm::vec3(1.5f + d.x, 1.5f + d.y * d.z, 1.2f + d.z * 0.5f);
    }
  const mapping::MapSpec& eq = mapping::findMap("equirect");
  const mapping::MapImage srcMap = mapping::makeMapImage(eq, src, "src");
  for (const mapping::MapSpec& m : mapping::allMaps()) {
    CAPTURE(m.name);
    const int n = 64;
    const mapping::MapImage mid = mapping::makeMapImage(m, mapping::resample(srcMap, m, m.aspectW * n, m.aspectH * n), "mid");
    const Image back = mapping::resample(mid, eq, 256, 128);
    double se = 0, sr = 0;
    for (size_t i = 0; i < src.pixels.size(); ++i) {
      se += glm::dot(back.pixels[i] - src.pixels[i], back.pixels[i] - src.pixels[i]);
      sr += glm::dot(src.pixels[i], src.pixels[i]);
    }
    CHECK(std::sqrt(se / sr) < 5e-3);
  }
}

TEST_CASE("maps: a layout of the wrong shape is refused with the file named") {
  CHECK(test::errorOf([] { mapping::checkSize(mapping::findMap("spheremap"), 512, 256, "probe.exr"); }) ==
        "probe.exr: a spheremap map must be 1:1 (sphere map / light probe (view dependent)), this one is 512x256");
  CHECK(test::errorOf([] { mapping::checkSize(mapping::findMap("cube"), 600, 100, "c.exr"); }).empty());
  CHECK(!test::errorOf([] { mapping::checkSize(mapping::findMap("cube-cross"), 400, 200, "x.exr"); }).empty());
  CHECK(test::errorOf([] { mapping::findMap("mercator"); }).find("unknown map 'mercator'") == 0);
}

// Mean lookup error of a high-frequency pattern after resampling into map m (n per aspect unit),
// over uniform directions inside and outside a region.
static std::pair<double, double> regionalError(const mapping::MapSpec& m, int n, bool (*inRegion)(glm::vec3)) {
  auto pattern = [](glm::vec3 d) {
    return glm::vec3(2.0f + std::sin(23.0f * d.x) * std::sin(19.0f * d.y) * std::sin(17.0f * d.z));
  };
  Image src(1024, 512);
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 1024; ++x) src.at(x, y) = pattern(mapping::equirectUvToDir({(x + 0.5f) / 1024, (y + 0.5f) / 512}));
  const mapping::MapImage mi = mapping::makeMapImage(
      m, mapping::resample(mapping::makeMapImage(mapping::findMap("equirect"), src, "src"), m, m.aspectW * n, m.aspectH * n), "m");
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  double in = 0, out = 0;
  int nin = 0, nout = 0;
  for (int k = 0; k < 200000; ++k) {
    const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    const double e = glm::length(mi.lookup(d) - pattern(d));
    if (inRegion(d)) in += e, ++nin;
    else out += e, ++nout;
  }
  return {in / std::max(nin, 1), out / std::max(nout, 1)};
}

TEST_CASE("maps: error grows where the seed says each map is weak") {
  // Sphere map: the directions behind the ball are squeezed into the rim.
  const auto [rim, restS] = regionalError(mapping::findMap("spheremap"), 128, [](glm::vec3 d) { return d.z < -0.9f; });
  CAPTURE(rim);
  CAPTURE(restS);
  CHECK(rim > 3.0 * restS);
  // Equirect: bilinear lookups are fine at the poles (texels are small there), but a filtered
  // lookup is not: GL's LOD follows the longest footprint axis, and du explodes as 1/sin(theta),
  // so the mip chain over-blurs the caps (formulas.md pitfalls; three.js #15390).
  {
    auto pattern = [](glm::vec3 d) {
      return glm::vec3(2.0f + std::sin(23.0f * d.x) * std::sin(19.0f * d.y) * std::sin(17.0f * d.z));
    };
    Image img(512, 256);
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 512; ++x) img.at(x, y) = pattern(mapping::equirectUvToDir({(x + 0.5f) / 512, (y + 0.5f) / 256}));
    const Environment env = makeEnvironment(img, 0, 0, "pattern");
    std::mt19937 rng(9);
    std::normal_distribution<float> g;
    double pole = 0, rest = 0;
    int np = 0, nr = 0;
    const float footprint = conv::kPi / 256;  // one texel row
    for (int k = 0; k < 100000; ++k) {
      const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
      const glm::vec3 t = glm::normalize(glm::cross(d, std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1)));
      const glm::vec3 b = glm::cross(d, t);
      const double e = glm::length(env.environmentRadiance(d, footprint * t, footprint * b) - pattern(d));
      if (std::abs(d.y) > 0.995f) pole += e, ++np;
      else rest += e, ++nr;
    }
    CAPTURE(pole / np);
    CAPTURE(rest / nr);
    CHECK(pole / np > 2.0 * rest / nr);
  }
  // Cube: the face centres have the largest texels, so the coarsest sampling.
  const auto [centre, restC] = regionalError(mapping::findMap("cube"), 48, [](glm::vec3 d) {
    const glm::vec3 a = glm::abs(d);
    return std::max(a.x, std::max(a.y, a.z)) > 0.98f;
  });
  CAPTURE(centre);
  CAPTURE(restC);
  CHECK(centre > restC);
  // The equal-area isocube spreads the error evenly: no region more than 1.5x another.
  const auto [isoCentre, isoRest] = regionalError(mapping::findMap("isocube"), 48, [](glm::vec3 d) {
    const glm::vec3 a = glm::abs(d);
    return std::max(a.x, std::max(a.y, a.z)) > 0.98f;
  });
  CAPTURE(isoCentre);
  CAPTURE(isoRest);
  CHECK(isoCentre < 1.5 * isoRest);
}

TEST_CASE("maps: convert A -> B -> equirect for every pair: within 1% of the source - 2% through a rim map") {
  // A smooth HDR source (values 0.2 .. 30): the error is resampling's, not the pattern's.
  Image src(256, 128);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) {
      const glm::vec3 d = mapping::equirectUvToDir({(x + 0.5f) / 256, (y + 0.5f) / 128});
      src.at(x, y) = glm::vec3(0.2f + 29.8f * std::pow(0.5f + 0.5f * d.y, 4.0f), 1.0f + d.x * d.z, 1.5f + d.z);
    }
  const mapping::MapSpec& eq = mapping::findMap("equirect");
  const mapping::MapImage srcMap = mapping::makeMapImage(eq, src, "src");
  const Image direct = mapping::resample(srcMap, eq, 128, 64);
  double worst = 0, worstRim = 0;
  std::string worstPair, worstRimPair;
  for (const mapping::MapSpec& a : mapping::allMaps()) {
    const int na = 48;
    const mapping::MapImage ia = mapping::makeMapImage(a, mapping::resample(srcMap, a, a.aspectW * na, a.aspectH * na), a.name);
    for (const mapping::MapSpec& b : mapping::allMaps()) {
      const int nb = 48;
      const mapping::MapImage ib = mapping::makeMapImage(b, mapping::resample(ia, b, b.aspectW * nb, b.aspectH * nb), b.name);
      const Image back = mapping::resample(ib, eq, 128, 64);
      double se = 0, sr = 0;
      for (size_t i = 0; i < back.pixels.size(); ++i) {
        const glm::vec3 e = back.pixels[i] - direct.pixels[i];
        se += glm::dot(e, e);
        sr += glm::dot(direct.pixels[i], direct.pixels[i]);
      }
      const double rel = std::sqrt(se / sr);
      // The sphere map and angular probe squeeze the back directions into their rim.
      const bool rim = a.name == "spheremap" || b.name == "spheremap" || a.name == "angular" || b.name == "angular";
      if (rim && rel > worstRim) worstRim = rel, worstRimPair = a.name + " -> " + b.name;
      if (!rim && rel > worst) worst = rel, worstPair = a.name + " -> " + b.name;
    }
  }
  CAPTURE(worstPair);
  CAPTURE(worst);
  CAPTURE(worstRimPair);
  CAPTURE(worstRim);
  CHECK(worst < 0.01);     // the stated error of a double conversion at 48 texels per unit
  CHECK(worstRim < 0.02);  // through a rim map
}

// resample's generic supersampled loop (maps.h), written out with the public MapSpec functions:
// resample's table-driven path for the cube face list must give its texels to the bit.
static Image resampleByTheDefinition(const mapping::MapImage& src, const mapping::MapSpec& to, int w, int h, int k) {
  Image out(w, h);
  const float e = 0.25f / (k * float(std::max(w, h)));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      glm::dvec3 sum(0.0);
      double wsum = 0.0;
      for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
          const glm::vec2 uv(float((i + (a + 0.5) / k) / w), float((j + (b + 0.5) / k) / h));
          glm::vec3 d, x0, x1, y0, y1;
          to.uvToDir(uv, d);
          to.uvToDir(uv - glm::vec2(e, 0), x0);
          to.uvToDir(uv + glm::vec2(e, 0), x1);
          to.uvToDir(uv - glm::vec2(0, e), y0);
          to.uvToDir(uv + glm::vec2(0, e), y1);
          const double wt = glm::length(glm::cross(glm::dvec3(x1 - x0), glm::dvec3(y1 - y0)));
          sum += glm::dvec3(src.lookup(d)) * wt;
          wsum += wt;
        }
      out.at(i, j) = glm::vec3(sum / wsum);
    }
  return out;
}

TEST_CASE("maps: resample into a cube gives the texels of its definition to the bit - equirect and cube sources") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u01(0.0f, 4.0f);
  const mapping::MapSpec& eq = mapping::findMap("equirect");
  const mapping::MapSpec& cb = mapping::findMap("cube");
  Image e(64, 32), c(6 * 16, 16);
  for (glm::vec3& p : e.pixels) p = {u01(rng), u01(rng), u01(rng)};
  for (glm::vec3& p : c.pixels) p = {u01(rng), u01(rng), u01(rng)};
  const Texture2D et = Texture2D::fromImage(e, eq.wrapS, eq.wrapT, false);
  // Texel sizes give k = 3 (equirect, the inline lookup) and k = 4 (cube, the map's lookup).
  const mapping::MapImage sources[] = {mapping::viewMapImage(eq, et, "equirect"), mapping::makeMapImage(cb, c, "cube")};
  const int ks[] = {3, 4};
  const int ns[] = {16, 9};
  for (int s = 0; s < 2; ++s) {
    CAPTURE(s);
    const int n = ns[s];
    const Image got = mapping::resample(sources[s], cb, 6 * n, n);
    const Image want = resampleByTheDefinition(sources[s], cb, 6 * n, n, ks[s]);
    int differ = 0;
    for (size_t t = 0; t < got.pixels.size(); ++t) differ += got.pixels[t] != want.pixels[t];
    CHECK(differ == 0);
  }
}
