// Light sources of the scene (GL-free). Each kind is described once (src/scene/light_kinds.h
// lists them; src/scene/lights/<name>.cpp describes one): its typed parameters, strength,
// checks, the seed's "light at its centre" irradiance E_L, its exact irradiance where one
// exists, its drawn shape, and its reference integration over the part of it seen above the
// horizon. What is written here reads those descriptions: config parsing, uniform packing, the
// GLSL dispatch, drawing, the reference, editing.
// GLSL twin: glsl/scene/lights.glsl and glsl/scene/lights/<name>.glsl (same names).
#pragma once
#include <glm/glm.hpp>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "scene/light_kinds.h"

namespace shadelab {

enum class LightKind {
#define SHADELAB_LIGHT_ENUM(E, name) E,
  SHADELAB_LIGHT_KINDS(SHADELAB_LIGHT_ENUM)
#undef SHADELAB_LIGHT_ENUM
};

// The most lights a scene holds, and vertices a light has: the GLSL uniform arrays' sizes.
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxLightVertices = 8;
// The floats a light holds for its kind's own parameters (Light::own; a rect's half edges take 6).
inline constexpr int kLightOwnFloats = 8;

// A light: what its kind's parameters set. The fields every technique reads (its centre, normal,
// size, emission, vertices, sides) are named; what only its kind reads is in `own`, laid out by
// the kind's parameters (LightParam::Own). Fields a kind does not use keep these defaults, and
// are packed as they are.
struct Light {
  LightKind kind = LightKind::Sphere;
  glm::vec3 position{0.0f};      // the centre: given (point, sphere, disc, rect) or derived (polygon, tube)
  glm::vec3 direction{0, 1, 0};  // unit. directional: towards the light; disc, rect, polygon: the lit side's normal
  float radius = 0.0f;           // sphere, disc, tube (m)
  // Colour x strength: point: intensity I (W/sr); directional: irradiance E (W/m^2, facing);
  // area lights: radiance L (W/(m^2 sr)), constant over the surface.
  glm::vec3 emission{1.0f};
  std::vector<glm::vec3> vertices{};   // polygon: its vertices; rect: its corners (derived); tube: its ends
  bool twoSided = false;               // rect, polygon: lit on both sides
  // The kind's own parameters (a rect's half edges), at the places its LightParam list gives;
  // packed for GLSL as they are (glsl/scene/lights.glsl: lightOwn).
  std::array<float, kLightOwnFloats> own{};
};
// Floats at..at+2 of L.own as a vector (a kind's own vector parameter, LightParam::Own{at}).
inline glm::vec3 ownVec3(const Light& L, int at) { return {L.own[size_t(at)], L.own[size_t(at) + 1], L.own[size_t(at) + 2]}; }
inline void setOwnVec3(Light& L, int at, glm::vec3 v) { L.own[size_t(at)] = v.x, L.own[size_t(at) + 1] = v.y, L.own[size_t(at) + 2] = v.z; }

// One parameter of a kind, as the config writes it: typed, with its range, unit and help, and
// where it lives: a Light field that techniques read, or floats of Light::own from `own` (the
// kind's own state, which nothing outside its files names). Config parsing and checks, the
// uniforms, the cache key, the panel and the app's save all read a light through these.
struct LightParam {
  enum class Type {
    Point,      // a position (m), |x|, |y|, |z| <= limits::kMaxCoordinate
    Vector,     // a displacement (m), length in [min, max]
    Direction,  // non-zero; normalised when read
    Length,     // a distance (m) in [min, max]
    Flag,       // true / false
    Points,     // a list of positions, count in [min, max] (Light::vertices)
    Angle,      // an angle (degrees) in [min, max]; unchanged by a resize
  };
  struct Own {
    int at;  // the first of its floats in Light::own
  };
  const char* name;
  Type type;
  const char* help;
  double min = 0, max = 0;
  bool required = true;  // else the kind's example light holds its default
  glm::vec3 Light::*vecField = nullptr;
  float Light::*realField = nullptr;
  bool Light::*flagField = nullptr;
  int own = -1;  // >= 0: its floats start at Light::own[own]

  static LightParam point(const char* name, glm::vec3 Light::*f, const char* help);
  static LightParam vector(const char* name, glm::vec3 Light::*f, double minLength, double maxLength, const char* help);
  static LightParam vector(const char* name, Own at, double minLength, double maxLength, const char* help);
  static LightParam direction(const char* name, glm::vec3 Light::*f, const char* help);
  static LightParam length(const char* name, float Light::*f, double lo, double hi, const char* help);
  static LightParam length(const char* name, Own at, double lo, double hi, const char* help);
  static LightParam angle(const char* name, Own at, double loDeg, double hiDeg, const char* help);
  static LightParam flagParam(const char* name, bool Light::*f, const char* help);  // optional
  static LightParam points(const char* name, int minCount, int maxCount, const char* help);
  const char* unit() const;  // "m", "degrees", "" (directions, flags)
  // The floats it sets: 3 (Point, Vector, Direction), 1 (Length, Angle), 0 (Flag, Points: vertices).
  int floatCount() const;
  // Its value in L, by type (Point, Vector, Direction: vec; Length, Angle: real; Flag: flag).
  glm::vec3 vec(const Light& L) const;
  float real(const Light& L) const;
  bool flag(const Light& L) const;
  void setVec(Light& L, glm::vec3 v) const;
  void setReal(Light& L, float v) const;
  void setFlag(Light& L, bool v) const;
  // Its floatCount() floats in L, for a control that edits them in place.
  float* floats(Light& L) const;
  const float* floats(const Light& L) const;
  bool sets(glm::vec3 Light::*f) const { return vecField == f; }
};

// What the strength key of a kind means: emission = color (in [0, 1]) x strength.
struct LightStrength {
  const char* key;   // "radiance"
  const char* unit;  // "W/(m^2 sr)"
  const char* meaning;
};

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), for the reference quadrature.
struct GaussLegendre {
  explicit GaussLegendre(int n);
  std::vector<double> x, w;
};

// Quadrature nodes per piece and dimension used by the techniques' references (convergence
// measured in tests/test_lights.cpp).
inline constexpr int kReferenceOrder = 24;

// Integrand of the reference: f(omega) per channel, omega a unit direction from p.
using LightIntegrand = glm::dvec3 (*)(const glm::dvec3& omega, const void* ctx);
// The irradiance's integrand max(n.omega, 0), ctx: &n (a glm::dvec3, unit).
glm::dvec3 clampedCosine(const glm::dvec3& omega, const void* normal);

// Where p stands towards L where a method may lose its meaning (the rows' domain, technique.h):
// inside a sphere or tube light (it is on every side), in the plane of a rect, polygon or disc
// light (seen edge-on: no solid angle), at a point light (1/d^2 unbounded), or apart from it.
// The same float tests as the twins' branches, so that both name the same points.
enum class LightPlace { Apart, Inside, InPlane, AtPoint };

struct LightKindSpec {
  LightKind kind;
  const char* name;     // the config's kind = "..."
  const char* summary;  // for `list` and the panel
  // Which way it sends its light, for `shadelab scene`'s "sides" ("emits to every side"); null:
  // a planar light, to its normal's side or, two-sided, to both.
  const char* sides = nullptr;
  LightStrength strength;
  std::vector<LightParam> params;
  // What derive() sets that `shadelab scene` writes after the parameters, read as they are (a
  // rect's corners and normal); empty: nothing.
  std::vector<LightParam> derived{};
  Light example;        // the panel's "add", and the defaults of optional parameters
  const char* glsl;     // under glsl/: defines <prefix>CentreIrradiance, and <prefix>Intersect when drawn
  const char* glslPrefix;
  // Geometry the parameters imply (a rect's corners, a polygon's centroid); null: none.
  void (*derive)(Light&) = nullptr;
  // What a light of this kind may not be beyond each parameter's range (a polygon neither planar
  // nor convex); "" when it is fine. Runs after derive.
  std::string (*check)(const Light&) = nullptr;
  // The seed's view (RTR 4th ed. §10.1): the light as if at its centre; unit l towards it and
  // E_L, the irradiance on a surface facing l. At d = 0, l is n.
  glm::vec3 (*centreIrradiance)(const Light&, glm::vec3 p, glm::vec3 n, glm::vec3& l) = nullptr;
  // Exact irradiance at p with normal n, horizon clipped, in closed form (double), per unit
  // emission; null where there is none.
  double (*exactIrradiance)(const Light&, glm::dvec3 p, glm::dvec3 n) = nullptr;
  // The drawn shape: the nearest hit along the ray at t > 1e-4 and the radiance seen there (an
  // unlit back is black); null: nothing to draw (point, directional).
  bool (*intersect)(const Light&, glm::vec3 ro, glm::vec3 rd, float& t, glm::vec3& radiance) = nullptr;
  // The reference: the integral of f over the directions from p that reach the light above the
  // horizon of n (n.omega > 0), per unit emission; a delta light gives f(l) (times 1/d^2 for a point).
  glm::dvec3 (*integrate)(const Light&, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule, LightIntegrand f,
                          const void* ctx) = nullptr;
  // The directions cos(rho) r + sin(rho) e from p (r, e orthonormal), rho in [0, pi], that reach
  // the lit side: one interval [rho0, rho1] (a convex light), in closed form; false: none. Null:
  // polar.h's quadrature finds it by marching the drawn shape and bisecting its ends.
  bool (*arc)(const Light&, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& rho0, double& rho1) = nullptr;
  // The same interval as t = tan(rho / 2) in [0, infinity] (infinity: rho = pi), found without an
  // angle (polar.h's quadrature works in t: an arc tangent and a tangent less an azimuth); null:
  // polar.h takes arc's angles' tangents.
  bool (*arcHalfTan)(const Light&, glm::dvec3 p, glm::dvec3 r, glm::dvec3 e, double& t0, double& t1) = nullptr;
  // Where p stands towards the light (lightPlace): the same float tests as the twins' branches;
  // null: always Apart (a directional light).
  LightPlace (*place)(const Light&, glm::vec3 p) = nullptr;
  // The benchmarks' light of this kind (placeLight): its centre at `centre`, its lit side
  // towards `facing`, turned by `tilt` (radians) out of the level about the line to `facing`,
  // of the kind's benchmark size and unit emission; null: the kind is not benchmarked.
  Light (*build)(glm::vec3 centre, glm::vec3 facing, float tilt) = nullptr;
};

// The kinds in light_kinds.h's order (the GLSL constants LIGHT_<NAME> are their indices).
const std::vector<const LightKindSpec*>& lightKinds();
const LightKindSpec& lightKindSpec(LightKind k);
const char* lightKindName(LightKind k);
// Throws Error naming the known kinds when there is no such name.
LightKind parseLightKind(const std::string& s);
std::string lightKindNames();  // "point, directional, ..."
// The parameter `name` of kind k; throws Error when it has none (a bug, not input).
const LightParam& lightParam(LightKind k, const std::string& name);

// An area light (a kind with a drawn shape) of radius 0: a sphere, disc or tube of radius 0
// (a polygon's radius is its area's, sqrt(A/pi), and its check refuses a zero area). It has no
// surface, so at its finite radiance it gives no light (a sphere's intensity pi r^2 L -> 0): no
// technique shades it (LightUse), and every kind's reference gives 0 for it at once.
bool lightHasNoSize(const Light& L);

// Whether the shading point (the origin here) lies strictly within radius of the segment L0 + t Ld,
// t in [0, 1], L0 its start relative to the point: inside a tube light, or a sphere light where
// Ld = 0. GLSL twin: glsl/scene/lights/tube.glsl (same name).
bool insideCapsule(glm::vec3 L0, glm::vec3 Ld, float radius);

// The place() of a planar kind (rect, polygon, disc): InPlane where p is in its plane.
LightPlace planarLightPlace(const Light& L, glm::vec3 p);
// Where p stands towards L (its kind's place(); Apart for a kind without one).
LightPlace lightPlace(const Light& L, glm::vec3 p);

// For a build(): a unit vector across n, level (perpendicular to +Y) unless n is within about
// 8 degrees of vertical (then perpendicular to +X).
glm::vec3 levelAcross(glm::vec3 n);
// The benchmarks' light of kind k (its build(), derived and checked): at `centre`, facing
// `facing`, turned by `tilt`. Throws Error naming the kinds that have one when k has none.
Light placeLight(LightKind k, glm::vec3 centre, glm::vec3 facing, float tilt = 0.0f);

// A light made from its kind's example (the panel's "add").
Light exampleLight(LightKind k);
// Runs the kind's derive() (after a light's parameters are set or edited).
void deriveLight(Light& L);
// Every parameter's range and the kind's own check; "" when the light is fine, else what is wrong
// ("radius: ..."), for the config's messages and the panel's edits.
std::string checkLight(const Light& L);

// The rig used when a config gives no [[lights]] (config/default.toml lists the same lights):
// a warm sphere key light, a cool sphere light low on the left, sunk into the floor, and a disc overhead.
std::vector<Light> defaultLightRig();

// The seed's view of a light as if it sat at its centre (the kind's centreIrradiance).
glm::vec3 lightCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l);

// The nearest drawn light along the ray closer than tMax: its radiance.
bool nearestLightSurface(std::span<const Light> lights, glm::vec3 ro, glm::vec3 rd, float tMax, glm::vec3& radiance);

// The exact reference: sum over the lights of emission * integral of f(omega) over the part of
// the light seen from p above the horizon of n (each kind's integrate). f includes the cosine
// n.omega when irradiance is wanted. rule: nodes per piece and dimension (tests/test_lights.cpp).
glm::dvec3 integrateLights(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                           LightIntegrand f, const void* ctx);
// The exact irradiance E(p, n) from the lights (f = n.omega).
glm::dvec3 referenceIrradiance(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule);

// The lights as glsl/scene/lights.glsl's uniform arrays, index i of each for light i; vertices
// at i * kMaxLightVertices + k, own floats (Light::own) at i * kLightOwnFloats + k. Throws Error
// past kMaxLights.
struct LightUniforms {
  int count = 0;
  std::vector<int> kind, vertexCount, twoSided;
  std::vector<glm::vec3> position, direction, emission, vertex;
  std::vector<float> radius, own;
};
LightUniforms packLights(std::span<const Light> lights);

// scene/light_kinds.glsl, made from the kinds: LIGHT_<NAME> constants, an accessor for each of
// a kind's own parameters (<prefix><Name>(Light L): rect's half_u is rectHalfU), each kind's
// GLSL file, and the dispatch (lightCentreIrradiance, lightIntersect) by kind.
std::string lightKindsGlsl();

// Edits (the app): move by delta; rotate by R about the light's centre; scale its size about the
// centre by s (lengths, half edges, vertices). Each runs deriveLight; the caller checks.
void moveLight(Light& L, glm::vec3 delta);
void rotateLight(Light& L, const glm::mat3& R);
void scaleLight(Light& L, float s);

}  // namespace shadelab
