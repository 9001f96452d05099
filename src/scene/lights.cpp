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
  return {.name = name, .type = Type::Point, .help = help, .vecField = f};
}
LightParam LightParam::vector(const char* name, glm::vec3 Light::*f, double minLength, double maxLength, const char* help) {
  return {.name = name, .type = Type::Vector, .help = help, .min = minLength, .max = maxLength, .vecField = f};
}
LightParam LightParam::vector(const char* name, Own at, double minLength, double maxLength, const char* help) {
  return {.name = name, .type = Type::Vector, .help = help, .min = minLength, .max = maxLength, .own = at.at};
}
LightParam LightParam::direction(const char* name, glm::vec3 Light::*f, const char* help) {
  return {.name = name, .type = Type::Direction, .help = help, .vecField = f};
}
LightParam LightParam::length(const char* name, float Light::*f, double lo, double hi, const char* help) {
  return {.name = name, .type = Type::Length, .help = help, .min = lo, .max = hi, .realField = f};
}
LightParam LightParam::length(const char* name, Own at, double lo, double hi, const char* help) {
  return {.name = name, .type = Type::Length, .help = help, .min = lo, .max = hi, .own = at.at};
}
LightParam LightParam::angle(const char* name, Own at, double loDeg, double hiDeg, const char* help) {
  return {.name = name, .type = Type::Angle, .help = help, .min = loDeg, .max = hiDeg, .own = at.at};
}
LightParam LightParam::flagParam(const char* name, bool Light::*f, const char* help) {
  return {.name = name, .type = Type::Flag, .help = help, .required = false, .flagField = f};
}
LightParam LightParam::points(const char* name, int minCount, int maxCount, const char* help) {
  return {.name = name, .type = Type::Points, .help = help, .min = double(minCount), .max = double(maxCount)};
}
const char* LightParam::unit() const {
  return type == Type::Direction || type == Type::Flag ? "" : type == Type::Angle ? "degrees" : "m";
}
int LightParam::floatCount() const {
  return type == Type::Point || type == Type::Vector || type == Type::Direction ? 3 : type == Type::Length || type == Type::Angle ? 1 : 0;
}
float* LightParam::floats(Light& L) const {
  SHADELAB_ASSERT(floatCount() > 0, std::string("light parameter '") + name + "' holds no floats");
  if (own >= 0) return &L.own[size_t(own)];
  return vecField ? &(L.*vecField).x : &(L.*realField);
}
const float* LightParam::floats(const Light& L) const { return floats(const_cast<Light&>(L)); }
glm::vec3 LightParam::vec(const Light& L) const {
  SHADELAB_ASSERT(floatCount() == 3, std::string("light parameter '") + name + "' is not a vector");
  const float* f = floats(L);
  return {f[0], f[1], f[2]};
}
float LightParam::real(const Light& L) const {
  SHADELAB_ASSERT(floatCount() == 1, std::string("light parameter '") + name + "' is not a number");
  return *floats(L);
}
bool LightParam::flag(const Light& L) const {
  SHADELAB_ASSERT(flagField != nullptr, std::string("light parameter '") + name + "' is not a flag");
  return L.*flagField;
}
void LightParam::setVec(Light& L, glm::vec3 v) const {
  SHADELAB_ASSERT(floatCount() == 3, std::string("light parameter '") + name + "' is not a vector");
  float* f = floats(L);
  f[0] = v.x, f[1] = v.y, f[2] = v.z;
}
void LightParam::setReal(Light& L, float v) const {
  SHADELAB_ASSERT(floatCount() == 1, std::string("light parameter '") + name + "' is not a number");
  *floats(L) = v;
}
void LightParam::setFlag(Light& L, bool v) const {
  SHADELAB_ASSERT(flagField != nullptr, std::string("light parameter '") + name + "' is not a flag");
  L.*flagField = v;
}

const std::vector<const LightKindSpec*>& lightKinds() {
  static const std::vector<const LightKindSpec*> table = {
#define SHADELAB_LIGHT_ROW(E, name) &light_kinds::name(),
      SHADELAB_LIGHT_KINDS(SHADELAB_LIGHT_ROW)
#undef SHADELAB_LIGHT_ROW
  };
  return table;
}

const LightParam& lightParam(LightKind k, const std::string& name) {
  for (const LightParam& p : lightKindSpec(k).params)
    if (name == p.name) return p;
  throw Error(std::string("a ") + lightKindName(k) + " light has no parameter '" + name + "'");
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

LightPlace planarLightPlace(const Light& L, glm::vec3 p) {
  return glm::dot(L.direction, p - L.position) == 0.0f ? LightPlace::InPlane : LightPlace::Apart;
}

glm::vec3 levelAcross(glm::vec3 n) {
  return glm::normalize(glm::cross(std::fabs(n.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0), n));
}

LightPlace lightPlace(const Light& L, glm::vec3 p) {
  const auto place = lightKindSpec(L.kind).place;
  return place ? place(L, p) : LightPlace::Apart;
}

Light placeLight(LightKind k, glm::vec3 centre, glm::vec3 facing, float tilt) {
  const LightKindSpec& spec = lightKindSpec(k);
  if (!spec.build) {
    std::string built;
    for (const LightKindSpec* s : lightKinds())
      if (s->build) built += (built.empty() ? "" : ", ") + std::string(s->name);
    throw Error(std::string("a ") + spec.name + " light has no benchmark placement (kinds with one: " + built + ")");
  }
  Light L = spec.build(centre, facing, tilt);
  L.kind = k;
  deriveLight(L);
  if (const std::string why = checkLight(L); !why.empty()) throw Error(std::string("a placed ") + spec.name + " light: " + why);
  return L;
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
        if (!inBox(p.vec(L))) return name + ": must be finite, each coordinate within +-1e4 m";
        break;
      case LightParam::Type::Vector: {
        const double len = glm::length(glm::dvec3(p.vec(L)));
        if (!finite(p.vec(L)) || !limits::inFloatRange(len, p.min, p.max)) return name + ": its length must lie in " + range + " m";
        break;
      }
      case LightParam::Type::Direction:
        if (!finite(p.vec(L)) || !(glm::length(glm::dvec3(p.vec(L))) > 1e-6)) return name + ": must be a non-zero vector";
        break;
      case LightParam::Type::Length:
        if (!limits::inFloatRange(p.real(L), p.min, p.max)) return name + ": must lie in " + range + " m";
        break;
      case LightParam::Type::Angle:
        if (!limits::inFloatRange(p.real(L), p.min, p.max)) return name + ": must lie in " + range + " degrees";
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
  u.own.reserve(lights.size() * kLightOwnFloats);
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
    u.own.insert(u.own.end(), L.own.begin(), L.own.end());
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
  // A kind's own parameters, read from u_lightOwn by name: <prefix><Name>(L) (half_u: rectHalfU).
  for (const LightKindSpec* k : lightKinds())
    for (const LightParam& p : k->params) {
      if (p.own < 0) continue;
      std::string fn = k->glslPrefix;
      bool up = true;
      for (const char* c = p.name; *c; ++c)
        if (*c == '_') up = true;
        else fn += up ? char(std::toupper(static_cast<unsigned char>(*c))) : *c, up = false;
      const std::string at = std::to_string(p.own);
      if (p.floatCount() == 3)
        s += "vec3 " + fn + "(Light L) { return vec3(lightOwn(L, " + at + "), lightOwn(L, " + at + " + 1), lightOwn(L, " + at +
             " + 2)); }  // " + p.name + "\n";
      else
        s += "float " + fn + "(Light L) { return lightOwn(L, " + at + "); }  // " + p.name + "\n";
    }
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

void moveLight(Light& L, glm::vec3 delta) {
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Point) p.setVec(L, p.vec(L) + delta);
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) v += delta;
  }
  deriveLight(L);
}

void rotateLight(Light& L, const glm::mat3& R) {
  const glm::vec3 c = L.position;  // stays where it is
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Vector || p.type == LightParam::Type::Direction) p.setVec(L, R * p.vec(L));
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) v = c + R * (v - c);
  }
  deriveLight(L);
}

void scaleLight(Light& L, float s) {
  const glm::vec3 c = L.position;
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    if (p.type == LightParam::Type::Length) p.setReal(L, p.real(L) * s);
    if (p.type == LightParam::Type::Vector) p.setVec(L, p.vec(L) * s);
    if (p.type == LightParam::Type::Points)
      for (glm::vec3& v : L.vertices) v = c + s * (v - c);
  }
  deriveLight(L);
}

}  // namespace shadelab
