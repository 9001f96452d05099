#include "scene/lights.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "core/conventions.h"
#include "core/error.h"
#include "core/limits.h"

namespace shadelab {

// Each kind's description, defined in src/scene/lights/<name>.cpp.
namespace light_kinds {
#define SHADELAB_LIGHT_DECLARE(E, name) const LightKindSpec& name();
SHADELAB_LIGHT_KINDS(SHADELAB_LIGHT_DECLARE)
#undef SHADELAB_LIGHT_DECLARE
}  // namespace light_kinds

namespace {
using conv::kPiD;
}

LightParam LightParam::point(const char* name, glm::vec3 Light::*f, const char* help) {
  return {.name = name, .type = Type::Point, .help = help, .vec = f};
}
LightParam LightParam::vector(const char* name, glm::vec3 Light::*f, double minLength, double maxLength, const char* help) {
  return {.name = name, .type = Type::Vector, .help = help, .min = minLength, .max = maxLength, .vec = f};
}
LightParam LightParam::direction(const char* name, glm::vec3 Light::*f, const char* help) {
  return {.name = name, .type = Type::Direction, .help = help, .vec = f};
}
LightParam LightParam::length(const char* name, float Light::*f, double lo, double hi, const char* help) {
  return {.name = name, .type = Type::Length, .help = help, .min = lo, .max = hi, .real = f};
}
LightParam LightParam::flagParam(const char* name, bool Light::*f, const char* help) {
  return {.name = name, .type = Type::Flag, .help = help, .required = false, .flag = f};
}
LightParam LightParam::points(const char* name, int minCount, int maxCount, const char* help) {
  return {.name = name, .type = Type::Points, .help = help, .min = double(minCount), .max = double(maxCount)};
}
const char* LightParam::unit() const {
  return type == Type::Direction || type == Type::Flag ? "" : "m";
}

const std::vector<const LightKindSpec*>& lightKinds() {
  static const std::vector<const LightKindSpec*> table = {
#define SHADELAB_LIGHT_ROW(E, name) &light_kinds::name(),
      SHADELAB_LIGHT_KINDS(SHADELAB_LIGHT_ROW)
#undef SHADELAB_LIGHT_ROW
  };
  return table;
}

const LightKindSpec& lightKindSpec(LightKind k) {
  const LightKindSpec& spec = *lightKinds().at(size_t(k));
  SHADELAB_ASSERT(spec.kind == k, std::string("light kind '") + spec.name + "' is not at its enumerator's index");
  return spec;
}

const char* lightKindName(LightKind k) { return lightKindSpec(k).name; }

std::string lightKindNames() {
  std::string s;
  for (const LightKindSpec* k : lightKinds()) s += (s.empty() ? "" : ", ") + std::string(k->name);
  return s;
}

LightKind parseLightKind(const std::string& s) {
  for (const LightKindSpec* k : lightKinds())
    if (s == k->name) return k->kind;
  throw Error("unknown light kind '" + limits::echo(s) + "' (known: " + lightKindNames() + ")");
}

bool lightHasNoSize(const Light& L) { return lightKindSpec(L.kind).intersect && !(L.radius > 0.0f); }

LightPlace lightPlace(const Light& L, glm::vec3 p) {
  switch (L.kind) {
    case LightKind::Sphere: return insideCapsule(L.position - p, glm::vec3(0.0f), L.radius) ? LightPlace::Inside : LightPlace::Apart;
    case LightKind::Tube:
      return L.vertices.size() == 2 && insideCapsule(L.vertices[0] - p, L.vertices[1] - L.vertices[0], L.radius) ? LightPlace::Inside
                                                                                                                 : LightPlace::Apart;
    case LightKind::Rect:
    case LightKind::Polygon:
    case LightKind::Disc: return glm::dot(L.direction, p - L.position) == 0.0f ? LightPlace::InPlane : LightPlace::Apart;
    case LightKind::Point: {
      const glm::vec3 d = L.position - p;
      return glm::dot(d, d) > 1e-20f ? LightPlace::Apart : LightPlace::AtPoint;  // pointCentreIrradiance's test
    }
    case LightKind::Directional: break;
  }
  return LightPlace::Apart;
}

Light exampleLight(LightKind k) {
  Light L = lightKindSpec(k).example;
  L.kind = k;
  deriveLight(L);
  return L;
}

void deriveLight(Light& L) {
  if (const auto derive = lightKindSpec(L.kind).derive) derive(L);
}

std::string checkLight(const Light& L) {
  const LightKindSpec& spec = lightKindSpec(L.kind);
  auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  auto inBox = [&](glm::vec3 v) {
    return finite(v) && std::abs(v.x) <= limits::kMaxCoordinate && std::abs(v.y) <= limits::kMaxCoordinate &&
           std::abs(v.z) <= limits::kMaxCoordinate;
  };
  char range[64];
  for (const LightParam& p : spec.params) {
    const std::string name = p.name;
    std::snprintf(range, sizeof range, "[%g, %g]", p.min, p.max);
    switch (p.type) {
      case LightParam::Type::Point:
        if (!inBox(L.*p.vec)) return name + ": must be finite, each coordinate within +-1e4 m";
        break;
      case LightParam::Type::Vector: {
        const double len = glm::length(glm::dvec3(L.*p.vec));
        if (!finite(L.*p.vec) || !limits::inFloatRange(len, p.min, p.max)) return name + ": its length must lie in " + range + " m";
        break;
      }
      case LightParam::Type::Direction:
        if (!finite(L.*p.vec) || !(glm::length(glm::dvec3(L.*p.vec)) > 1e-6)) return name + ": must be a non-zero vector";
        break;
      case LightParam::Type::Length:
        if (!limits::inFloatRange(L.*p.real, p.min, p.max)) return name + ": must lie in " + range + " m";
        break;
      case LightParam::Type::Flag: break;
      case LightParam::Type::Points:
        if (double(L.vertices.size()) < p.min || double(L.vertices.size()) > p.max)
          return name + ": needs " + std::to_string(int(p.min)) + " to " + std::to_string(int(p.max)) + " points, has " +
                 std::to_string(L.vertices.size());
        for (glm::vec3 v : L.vertices)
          if (!inBox(v)) return name + ": every point must be finite, each coordinate within +-1e4 m";
        break;
    }
  }
  if (!finite(L.emission) || L.emission.r < 0 || L.emission.g < 0 || L.emission.b < 0 ||
      std::max({L.emission.r, L.emission.g, L.emission.b}) > 1e6f)
    return std::string(spec.strength.key) + ": must lie in [0, 1e6] " + spec.strength.unit;
  if (spec.check) return spec.check(L);
  return "";
}

std::vector<Light> defaultLightRig() {
  // Keep in step with the [[lights]] of config/default.toml (tests/test_lights.cpp checks).
  return {
      {.kind = LightKind::Sphere, .position = {1.6f, 1.4f, 1.2f}, .direction = {0, 1, 0}, .radius = 0.35f, .emission = glm::vec3(1.0f, 0.9f, 0.75f) * 10.0f},
      {.kind = LightKind::Sphere, .position = {-1.5f, -0.7f, 0.5f}, .direction = {0, 1, 0}, .radius = 0.4f, .emission = glm::vec3(0.6f, 0.75f, 1.0f) * 6.0f},
      {.kind = LightKind::Disc, .position = {0.0f, 2.2f, 0.3f}, .direction = {0, -1, 0}, .radius = 0.5f, .emission = glm::vec3(1.0f) * 4.0f},
  };
}

glm::vec3 lightCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l) {
  return lightKindSpec(L.kind).centreIrradiance(L, p, n, l);
}

bool nearestLightSurface(std::span<const Light> lights, glm::vec3 ro, glm::vec3 rd, float tMax, glm::vec3& radiance) {
  radiance = glm::vec3(0.0f);
  bool found = false;
  for (const Light& L : lights) {
    const auto intersect = lightKindSpec(L.kind).intersect;
    float t = 0.0f;
    glm::vec3 seen;
    if (intersect && intersect(L, ro, rd, t, seen) && t < tMax) {
      tMax = t;
      found = true;
      radiance = seen;
    }
  }
  return found;
}

GaussLegendre::GaussLegendre(int n) : x(n), w(n) {
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPiD * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; ++k) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double dz = p0 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

glm::dvec3 integrateLights(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                           LightIntegrand f, const void* ctx) {
  glm::dvec3 sum(0.0);
  for (const Light& L : lights) sum += glm::dvec3(L.emission) * lightKindSpec(L.kind).integrate(L, p, n, rule, f, ctx);
  return sum;
}

glm::dvec3 clampedCosine(const glm::dvec3& omega, const void* normal) {
  return glm::dvec3(std::max(glm::dot(*static_cast<const glm::dvec3*>(normal), omega), 0.0));
}

glm::dvec3 referenceIrradiance(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule) {
  return integrateLights(lights, p, n, rule, clampedCosine, &n);
}

LightUniforms packLights(std::span<const Light> lights) {
  if (lights.size() > size_t(kMaxLights))
    throw Error(std::to_string(lights.size()) + " lights: at most " + std::to_string(kMaxLights) + " are supported");
  LightUniforms u;
  u.count = int(lights.size());
  u.vertex.assign(lights.size() * kMaxLightVertices, glm::vec3(0.0f));
  for (size_t i = 0; i < lights.size(); ++i) {
    const Light& L = lights[i];
    if (L.vertices.size() > size_t(kMaxLightVertices))
      throw Error(std::string("a ") + lightKindName(L.kind) + " light with " + std::to_string(L.vertices.size()) +
                  " vertices: at most " + std::to_string(kMaxLightVertices));
    u.kind.push_back(int(L.kind));
    u.position.push_back(L.position);
    u.direction.push_back(glm::normalize(L.direction));
    u.radius.push_back(L.radius);
    u.emission.push_back(L.emission);
    u.twoSided.push_back(int(L.twoSided));
    u.vertexCount.push_back(int(L.vertices.size()));
    std::copy(L.vertices.begin(), L.vertices.end(), u.vertex.begin() + i * kMaxLightVertices);
  }
  return u;
}

std::string lightKindsGlsl() {
  auto constant = [](const LightKindSpec& k) {
    std::string upper = k.name;
    for (char& c : upper) c = char(std::toupper(static_cast<unsigned char>(c)));
    return "LIGHT_" + upper;
  };
  std::string s =
      "// Generated from the light kinds (src/scene/light_kinds.h; `shadelab list --lights --glsl` prints it):\n"
      "// each kind's index, its GLSL file, and the dispatch by kind.\n";
  for (const LightKindSpec* k : lightKinds()) s += "const int " + constant(*k) + " = " + std::to_string(int(k->kind)) + ";\n";
  for (const LightKindSpec* k : lightKinds()) s += std::string("#include \"") + k->glsl + "\"\n";
  s += "\n// The seed's view of light L as if at its centre (RTR 4th ed. §10.1).\n"
       "vec3 lightCentreIrradiance(Light L, vec3 p, vec3 n, out vec3 l) {\n";
  for (const LightKindSpec* k : lightKinds())
    s += "  if (L.kind == " + constant(*k) + ") return " + k->glslPrefix + "CentreIrradiance(L, p, n, l);\n";
  s += "  l = n;\n  return vec3(0.0);\n}\n\n"
       "// The drawn shape of light L: the nearest hit along the ray and the radiance seen.\n"
       "bool lightIntersect(Light L, vec3 ro, vec3 rd, out float t, out vec3 radiance) {\n";
  for (const LightKindSpec* k : lightKinds())
    if (k->intersect)
      s += "  if (L.kind == " + constant(*k) + ") return " + k->glslPrefix + "Intersect(L, ro, rd, t, radiance);\n";
  s += "  t = 0.0;\n  radiance = vec3(0.0);\n  return false;\n}\n";
  return s;
}

namespace {
// The Light fields a kind's parameters name, by what an edit does to them.
template <class F>
void eachPoint(Light& L, F&& f) {
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Point) f(L.*p.vec);
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) f(v);
  }
}
}  // namespace

void moveLight(Light& L, glm::vec3 delta) {
  eachPoint(L, [&](glm::vec3& v) { v += delta; });
  deriveLight(L);
}

void rotateLight(Light& L, const glm::mat3& R) {
  const glm::vec3 c = L.position;  // stays where it is
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Vector || p.type == LightParam::Type::Direction) L.*p.vec = R * (L.*p.vec);
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) v = c + R * (v - c);
  }
  deriveLight(L);
}

void scaleLight(Light& L, float s) {
  const glm::vec3 c = L.position;
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Length) L.*p.real *= s;
    if (p.type == LightParam::Type::Vector) L.*p.vec *= s;
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) v = c + s * (v - c);
  }
  deriveLight(L);
}

}  // namespace shadelab
