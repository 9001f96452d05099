#include "cli/sh_command.h"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <iostream>
#include <sstream>

#include "core/error.h"
#include "core/limits.h"
#include "render/gl_renderer.h"
#include "scene/environment.h"
#include "sh/sh.h"
#include "sh/project.h"
#include "sh/ringing_window.h"

namespace shadelab::cli {

namespace {
struct ShCommand {
  std::string env, window = "none";
  int order = 3;
  float rotation = 0;
  std::vector<float> axis{0, 1, 0};
  bool json = false, glsl = false;
  CLI::App* add(CLI::App& app);  // registers the subcommand
  int run() const;               // throws Error on bad input
};
}  // namespace

CLI::App* ShCommand::add(CLI::App& app) {
  auto* c = app.add_subcommand("sh", "project an environment onto real spherical harmonics (coefficients, spectrum, GLSL)");
  c->add_option("--env,-e", env, "environment map (equirectangular, 2:1)")->required();
  c->add_option("--order,-l", order, "bands 0..order-1 (3 = SH9), 1.." + std::to_string(sh::kMaxProjectOrder))->capture_default_str();
  c->add_option("--window,-w", window, "none | hann | lanczos (Sloan 2008) | deringed (Sloan 2017: the smallest window that keeps irradiance >= 0), applied per band")->capture_default_str();
  c->add_option("--rotate-angle,--rotation", rotation, "degrees about --rotate-axis (right-handed), as environment.rotation")->capture_default_str();
  c->add_option("--rotate-axis", axis, "X,Y,Z: the axis of --rotate-angle, as environment.rotation_axis (default +Y); "
                "the coefficients are then turned by SH rotation matrices (Ivanic & Ruedenberg 1996)")
      ->delimiter(',')->expected(3)->capture_default_str();
  c->add_flag("--json", json, "print JSON");
  c->add_flag("--glsl", glsl, "print a GLSL snippet: irradiance coefficients and shIrradiance(n)");
  return c;
}

namespace {

std::string vec3Glsl(glm::dvec3 v) {
  char b[128];
  std::snprintf(b, sizeof b, "vec3(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return b;
}

// The recurrence of glsl/irradiance/sh_irradiance.glsl, reading a constant array.
std::string basisFunctionGlsl() {
  const gl::ShaderLoader loader(defaultGlslRoot());
  const std::string text = loader.readFile("irradiance/sh_irradiance.glsl");
  const size_t a = text.find("vec3 shEvaluate("), b = text.find("\n}\n", a);
  if (a == std::string::npos || b == std::string::npos)
    throw Error(loader.root() + "/irradiance/sh_irradiance.glsl: shEvaluate() not found");
  std::string f = text.substr(a, b + 3 - a);
  for (size_t p; (p = f.find("u_shIrradiance")) != std::string::npos;) f.replace(p, 14, "SH_IRRADIANCE");
  return f;
}

}  // namespace

int ShCommand::run() const {
  if (order < 1 || order > sh::kMaxProjectOrder)
    throw Error("--order " + std::to_string(order) + ": out of range [1, " + std::to_string(sh::kMaxProjectOrder) + "]");
  if (json && glsl) throw Error("--json and --glsl: choose one");
  if (env.empty()) throw Error("--env was given an empty value");
  limits::number("--rotate-angle", rotation, -360, 360, "degrees");  // NaN gave null coefficients
  if (axis.size() != 3) throw Error("--rotate-axis: expected X,Y,Z");
  for (float a : axis) limits::number("--rotate-axis", a, -1e6, 1e6, "");
  const glm::vec3 ax(axis[0], axis[1], axis[2]);
  if (!(glm::length(ax) > 1e-6f)) throw Error("--rotate-axis: must be a non-zero vector X,Y,Z");
  const sh::Window w = sh::parseWindow(window);
  const Environment e = loadEnvironment(env, rotation, 0, ax);
  // A turn about another axis than +Y: projected in the map's frame, then rotated (sh::project).
  const sh::Coeffs radiance = sh::project(e.map.levels[0], order, glm::transpose(e.envFromWorld));
  const std::vector<double> factors = sh::windowFactors(radiance, w);
  const sh::Coeffs windowed = sh::applyFactors(radiance, factors);
  const std::vector<glm::dvec3> spectrum = sh::powerSpectrum(windowed);
  // Never print a non-finite (or float-overflowing) coefficient as if it were a result.
  limits::checkFinite(radiance, env + ": SH coefficients");
  limits::checkFinite(spectrum, env + ": SH power spectrum");
  if (glsl) {
    const sh::Coeffs irr = sh::irradianceCoeffs(windowed, sh::Window::None);
    limits::checkFinite(irr, env + ": SH irradiance coefficients");
    std::ostringstream o;
    char turn[256];
    std::snprintf(turn, sizeof turn, " --rotate-angle %g --rotate-axis %g,%g,%g", rotation, axis[0], axis[1], axis[2]);
    // The coefficients are of the turned environment: a shader that turns n for it turns it twice.
    char carried[256];
    if (rotation == 0.0f)
      std::snprintf(carried, sizeof carried, "// the coefficients are of the map as stored (no turn)\n");
    else
      std::snprintf(carried, sizeof carried,
                    "// the coefficients carry the environment's turn of %g deg about (%g, %g, %g), right-handed (environment.rotation, "
                    "rotation_axis): do not turn n for it again\n", rotation, e.rotationAxis.x, e.rotationAxis.y, e.rotationAxis.z);
    o << "// shadelab sh --env " << env << " --order " << order << " --window " << sh::windowName(w) << turn << "\n" << carried
      << "// " << sh::kConvention << "\n"
      << "// E(n) = sum_lm A_l w_l L_lm Y_lm(n) (Ramamoorthi & Hanrahan 2001); n in lab axes, +Y up.\n"
      << "const vec3 SH_IRRADIANCE[" << irr.size() << "] = vec3[](\n";
    for (size_t i = 0; i < irr.size(); ++i) o << "    " << vec3Glsl(irr[i]) << (i + 1 < irr.size() ? ",\n" : ");\n");
    o << "\n" << basisFunctionGlsl() << "\n"
      << "vec3 shIrradiance(vec3 n) { return shEvaluate(vec3(n.z, n.x, n.y), " << order << "); }\n";
    std::cout << o.str();
    return 0;
  }
  if (json) {
    using nlohmann::ordered_json;
    ordered_json c = ordered_json::array(), s = ordered_json::array();
    for (const glm::dvec3& v : windowed) c.push_back({v.x, v.y, v.z});
    for (const glm::dvec3& v : spectrum) s.push_back({v.x, v.y, v.z});
    const ordered_json out = {{"env", env}, {"width", e.map.width()}, {"height", e.map.height()},
                              {"rotation_deg", rotation}, {"rotation_axis", {e.rotationAxis.x, e.rotationAxis.y, e.rotationAxis.z}},
                              {"order", order}, {"window", sh::windowName(w)}, {"window_factors", factors},
                              {"convention", sh::kConvention}, {"quantity", "radiance L_lm (window applied)"},
                              {"ordering", "l = 0 .. order-1, then m = -l .. l; index l(l+1)+m"},
                              {"coefficients", c}, {"spectrum", s}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: %dx%d, order %d, window %s, turned %g deg about (%g, %g, %g)\n%s\n", env.c_str(), e.map.width(),
              e.map.height(), order, sh::windowName(w), rotation, e.rotationAxis.x, e.rotationAxis.y, e.rotationAxis.z,
              sh::kConvention);
  for (int l = 0; l < order; ++l) {
    for (int m = -l; m <= l; ++m) {
      const glm::dvec3 v = windowed[sh::index(l, m)];
      std::printf("L_%d,%+d = %.6g %.6g %.6g\n", l, m, v.x, v.y, v.z);
    }
    std::printf("  band %d power %.6g %.6g %.6g\n", l, spectrum[l].x, spectrum[l].y, spectrum[l].z);
  }
  return 0;
}

void addShCommand(CLI::App& app, Subcommands& out) {
  auto c = std::make_shared<ShCommand>();
  CLI::App* a = c->add(app);
  out.push_back({a, [c] { return c->run(); }});
}

}  // namespace shadelab::cli
