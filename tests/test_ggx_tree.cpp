// The GGX full integral's cone tree (ggx-split-sum's reference, glossy::GgxFullIntegralTree)
// against its slow check, the brute force over every texel (glossy::ggxFullIntegral), on the
// same texel field: roughness 0.02 to 1, n.v 1 to 0.05, the small maps raw (wide texels: the
// horizon cuts them) and resampled as the reference resamples them, city (texel-constant and
// bilinear, the reference's source), and sunrise with its 33 000-bright sun in the lobe and at
// the horizon. The table is printed.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "glossy/ggx_full_integral.h"
#include "glossy/split_sum.h"
#include "helpers.h"
#include "mapping/equirect.h"
#include "scene/environment.h"

using namespace shadelab;

namespace {

// The tree's expansions are held to kTreeTolerance (5e-5) of each node's share; measured within
// 1e-5 of the brute force over this grid. 5e-5 is a sixth of the reference's own error on city
// (2.9e-4, bench references).
constexpr double kAgreement = 5e-5;

double relErr(glm::dvec3 a, glm::dvec3 b) { return glm::length(a - b) / std::max(glm::length(b), 1e-300); }

// A view at n.v = nv from n, its azimuth turned by phi.
glm::dvec3 viewAt(glm::dvec3 n, double nv, double phi) {
  const glm::dvec3 a = std::abs(n.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 t = glm::normalize(glm::cross(n, a)), b = glm::cross(n, t);
  return glm::normalize(nv * n + std::sqrt(1.0 - nv * nv) * (std::cos(phi) * t + std::sin(phi) * b));
}

struct Field {
  std::string name;
  glossy::TexelField field;
  glm::dvec3 hot{0.0};  // the brightest texel's direction, or 0
};

glm::dvec3 brightest(const Image& m) {
  int bx = 0, by = 0;
  float best = -1.0f;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (const glm::vec3 c = m.at(x, y); c.x + c.y + c.z > best) best = c.x + c.y + c.z, bx = x, by = y;
  return glm::dvec3(mapping::equirectUvToDir({(bx + 0.5f) / m.width, (by + 0.5f) / m.height}));
}

std::vector<Field> fields() {
  std::vector<Field> out;
  for (int h : {4, 32}) {
    Image m = test::latlong(h, [](glm::vec3 d) { return glm::vec3(0.2f) + glm::max(d, glm::vec3(0.0f)); });
    m.at(h / 2, h / 4) = glm::vec3(1000.0f);  // a hot texel
    const std::string size = std::to_string(2 * h) + "x" + std::to_string(h);
    out.push_back({size + " raw", glossy::TexelField::equirect(m), brightest(m)});
    // As the reference sums a map of few rows (ggx_split_sum.cpp: 256 rows at least).
    out.push_back({size + " to 256 rows", glossy::TexelField::equirect(m, glossy::Reconstruction::Bilinear, 256 / h), brightest(m)});
  }
  for (const char* name : {"city", "sunrise"}) {
    const Environment env = loadEnvironment(test::mediaPath(std::string("world/") + name + ".exr"), 0, 0);
    out.push_back({name, glossy::TexelField::equirect(env.map.levels[0]), brightest(env.map.levels[0])});
  }
  // The reference's own source: city's bilinear function (texel means, cut cells reading it).
  const Environment city = loadEnvironment(test::mediaPath("world/city.exr"), 0, 0);
  out.push_back({"city bilinear", glossy::TexelField::equirect(city.map.levels[0], glossy::Reconstruction::Bilinear),
                 brightest(city.map.levels[0])});
  return out;
}

}  // namespace

TEST_CASE("split sum: the GGX full integral's cone tree against the brute force - narrow - grazing - small maps - sunrise") {
  const glm::dvec3 f0(0.95, 0.93, 0.88);
  std::ostringstream table;
  char line[200];
  std::snprintf(line, sizeof line, "%-26s %6s %5s %-10s %11s %11s\n", "map", "rough", "n.v", "normal", "radiance", "irradiance");
  table << line;
  double worst = 0.0;
  for (const Field& f : fields()) {
    const glossy::GgxFullIntegralTree tree(f.field);
    for (double r : {0.02, 0.1, 0.4, 0.7, 1.0})
      for (double nv : {1.0, 0.3, 0.05}) {
        // Three normals; the last reflects the brightest texel (the sun) into the view.
        for (int k = 0; k < 3; ++k) {
          glm::dvec3 n, v;
          if (k < 2) {
            n = glm::normalize(k == 0 ? glm::dvec3(0.3, 0.8, 0.2) : glm::dvec3(-0.6, -0.2, 0.7));
            v = viewAt(n, nv, 0.7 + k);
          } else {
            // n with n.hot = nv, v the hot direction mirrored about n.
            const glm::dvec3 a = std::abs(f.hot.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
            const glm::dvec3 t = glm::normalize(glm::cross(f.hot, a));
            n = glm::normalize(nv * f.hot + std::sqrt(1.0 - nv * nv) * t);
            v = glm::reflect(-f.hot, n);
          }
          const glossy::FullIntegral slow = glossy::ggxFullIntegral(f.field, n, v, f0, r * r);
          const glossy::FullIntegral fast = tree(n, v, f0, r * r);
          const double er = relErr(fast.radiance, slow.radiance), ee = relErr(fast.irradiance, slow.irradiance);
          worst = std::max(worst, er);
          std::snprintf(line, sizeof line, "%-26s %6.2f %5.2f %-10s %11.2e %11.2e%s\n", f.name.c_str(), r, nv,
                        k == 2 ? "to hot" : (k == 0 ? "up" : "down"), er, ee, er <= kAgreement ? "" : "   <- apart");
          table << line;
          CAPTURE(f.name);
          CAPTURE(r);
          CAPTURE(nv);
          CAPTURE(k);
          CHECK(er <= kAgreement);
          // The irradiance is the same texel sum in another order (float within the leaves).
          CHECK(ee <= 1e-5);
        }
      }
  }
  MESSAGE("tree against brute force, relative error (worst radiance " << worst << "):\n" << table.str());
}
