// Light sources of the scene (GL-free): point, directional, sphere and disc lights, the seed's
// "light at its centre" irradiance E_L, the exact horizon-clipped sphere irradiance, and an
// exact reference by quadrature over each light's visible solid angle.
// GLSL twin: glsl/scene/lights.glsl (same names; the reference is CPU only).
#pragma once
#include <glm/glm.hpp>
#include <span>
#include <string>
#include <vector>

namespace shadelab {

enum class LightKind { Point = 0, Directional = 1, Sphere = 2, Disc = 3 };
LightKind parseLightKind(const std::string& s);  // throws Error
const char* lightKindName(LightKind k);

// The most lights a scene holds: the GLSL uniform arrays have this size (glsl/scene/lights.glsl).
inline constexpr int kMaxLights = 8;

struct Light {
  LightKind kind = LightKind::Sphere;
  glm::vec3 position{0.0f};         // point, sphere, disc: centre (m)
  glm::vec3 direction{0, 1, 0};     // unit. directional: towards the light; disc: normal, the lit side
  float radius = 0.0f;              // sphere, disc (m)
  // colour x strength: point: intensity I (W/sr); directional: irradiance E (W/m^2, facing);
  // sphere, disc: radiance L (W/(m^2 sr)), constant over the surface.
  glm::vec3 emission{1.0f};
};

// The rig used when a config gives no [[lights]] (config/default.toml lists the same lights):
// a warm sphere key light, a cool sphere light low on the left, sunk into the floor, and a disc overhead.
std::vector<Light> defaultLightRig();

// Quadrature nodes per piece and dimension used by the techniques' references (convergence
// measured in tests/test_lights.cpp).
inline constexpr int kReferenceOrder = 24;

// The seed's view of a light as if it sat at its centre: unit l towards it and E_L, the
// irradiance on a surface facing l (RTR 4th ed. §10.1: E_L = pi (r_L^2 / r^2) L_L for a sphere).
// point: I/d^2; directional: E; sphere: pi L min(r^2/d^2, 1); disc: pi L r^2/(r^2+d^2) max(m.(-l), 0)
// (Frostbite 2014 §4.7.2, exact on the disc's axis). At d = 0, l is `n` (the light is all around).
glm::vec3 lightCentreIrradiance(const Light& L, glm::vec3 p, glm::vec3 n, glm::vec3& l);

// Exact irradiance / L from a sphere of angular radius sigma (sin2Sigma = sin^2 sigma = r^2/d^2)
// whose centre is at angle theta from the normal, horizon clipped (Snyder 1996, in the form of
// Frostbite 2014 §4.7.2). sin2Sigma = 1: on the sphere, a half-space of light, pi (1+cos)/2;
// > 1: inside, pi (light from every direction); <= 0 (zero radius): 0. Double: the 1e-5 test.
double sphereIrradianceExact(double sin2Sigma, double cosTheta);

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), for the reference quadrature.
struct GaussLegendre {
  explicit GaussLegendre(int n);
  std::vector<double> x, w;
};

// Integrand of the reference: f(omega) per channel, omega a unit direction from p.
using LightIntegrand = glm::dvec3 (*)(const glm::dvec3& omega, const void* ctx);

// The exact reference: sum over the lights of emission * integral of f(omega) over the part of
// the light seen from p above the horizon of n (n.omega > 0), by Gauss-Legendre quadrature over
// the spherical cap (sphere) or the disc's area, split where the horizon starts to cut a ring
// and integrated over the visible arc only, so the integrand is smooth on every piece.
// f includes the cosine n.omega when irradiance is wanted. Delta lights (point, directional)
// contribute f(l) * E. rule: nodes per piece and dimension (see tests/test_lights.cpp).
glm::dvec3 integrateLights(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                           LightIntegrand f, const void* ctx, bool sphereOnly = false);
// The exact irradiance E(p, n) from the lights (f = n.omega).
glm::dvec3 referenceIrradiance(std::span<const Light> lights, glm::dvec3 p, glm::dvec3 n, const GaussLegendre& rule,
                               bool sphereOnly = false);

}  // namespace shadelab
