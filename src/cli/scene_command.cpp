#include "cli/scene_command.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "cli/scene_flags.h"
#include "core/image.h"
#include "core/conventions.h"
#include "mapping/equirect.h"
#include "scene/band_limit.h"
#include "sh/sh.h"
#include "sh/ringing_window.h"
#include "scene/scene.h"
#include "technique/registry.h"

namespace shadelab::cli {
namespace {
using json = nlohmann::ordered_json;

// A float as the shortest decimal that reads back as it (0.6, not 0.6000000238418579); -0 as 0.
double num(float x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x + 0.0f);
  return std::strtod(std::string(b, r.ptr).c_str(), nullptr);
}
json vec(glm::vec3 v) { return json::array({num(v.x), num(v.y), num(v.z)}); }
// A direction that is an axis in exact arithmetic, its float residue (cos(pi/2) = -4e-8) taken out.
json axis(glm::vec3 v) { return vec(glm::round(v * 1e6f) / 1e6f); }

// Rows of m (glm is column-major: m[c][r]).
json rows(const glm::mat3& m) {
  json out = json::array();
  for (int r = 0; r < 3; ++r) out.push_back(vec({m[0][r], m[1][r], m[2][r]}));
  return out;
}

json cameraJson(const LabConfig& c) {
  const CameraFrame f = cameraFrame(c.camera, c.output.width, c.output.height);
  return {{"model", "pinhole"},
          {"position", vec(c.camera.position)}, {"target", vec(c.camera.target)},
          {"right", vec(f.right)}, {"up", vec(f.up)}, {"forward", vec(f.forward)},
          {"fov_y_deg", num(c.camera.fovY)}, {"width", c.output.width}, {"height", c.output.height},
          {"pixel_centre", "(x + 0.5, y + 0.5)"}, {"row_0", "top"},
          {"ray", "normalize(forward + ((2 (x + 0.5) / width - 1) tan(fov_y / 2) width / height) right + "
                  "((1 - 2 (y + 0.5) / height) tan(fov_y / 2)) up), one ray per pixel"}};
}

json objectJson(const SceneObject& o) {
  json j = {{"kind", objectKindName(o.kind)}, {"center", vec(o.center)}};
  switch (o.kind) {
    case ObjectKind::Sphere: j["radius"] = num(o.radius); break;
    case ObjectKind::Plane:
      j["half_extent"] = num(o.radius), j["normal"] = vec({0, 1, 0}), j["sides"] = "two-sided (the normal faces the eye)";
      break;
    case ObjectKind::Torus: j["axis"] = vec({0, 1, 0}), j["major_radius"] = num(o.radius), j["minor_radius"] = num(o.minorRadius); break;
  }
  j["normals"] = "exact, analytic";
  return j;
}

json environmentJson(const LabConfig& c, const Technique& t) {
  const EnvironmentSettings& e = c.environment;
  // The same matrix Environment::envFromWorld holds (scene/environment.cpp), from the settings.
  const Environment probe = makeEnvironment(Image(8, 4), e.rotation, 0.0f, "scene", e.rotationAxis);
  const glm::vec2 uvC(0.5f, 0.5f), uvX(0.75f, 0.5f), uvTop(0.5f, 0.0f);
  return {{"file", e.file},
          {"projection", "equirectangular (latitude-longitude), 2:1"},
          {"orientation",
           {{"u", "0.5 + atan2(d.x, -d.z) / (2 pi), growing left to right"},
            {"v", "arccos(d.y) / pi, 0 at the top row"},
            {"centre_direction", axis(mapping::equirectUvToDir(uvC))},
            {"u_three_quarters_direction", axis(mapping::equirectUvToDir(uvX))},
            {"top_direction", axis(mapping::equirectUvToDir(uvTop))}}},
          {"rotation_deg", num(e.rotation)}, {"rotation_axis", vec(glm::normalize(e.rotationAxis))},
          {"map_from_world", rows(probe.envFromWorld)},
          {"map_from_world_note", "d_map = M d_world (rows listed); the map is read at d_map"},
          {"exposure_ev", num(e.exposure)}, {"radiance_scale", std::exp2(double(e.exposure))},
          {"texels",
           {{"negative", "0"}, {"nan", "0"}, {"negative_infinity", "0"}, {"positive_infinity", "the channel's largest finite texel"},
            {"subnormal", "0 (flushed)"}, {"applied", "once, as the map is read, and again after the exposure"}}},
          {"sh_order", e.shOrder}, {"sh_window", sh::windowName(e.shWindow)},
          {"shaded_by_technique", t.environment.needed(c.params.at(t.name))},
          {"background", "pixels that miss the object show the environment's radiance along their ray"}};
}

json lightJson(const Light& L, const Technique& t) {
  const LightKindSpec& k = lightKindSpec(L.kind);
  json j = {{"kind", k.name}};
  auto put = [&](const LightParam& p) {
    if (p.type == LightParam::Type::Points) {
      json pts = json::array();
      for (glm::vec3 v : L.vertices) pts.push_back(vec(v));
      j[p.name] = pts;
    } else if (p.type == LightParam::Type::Flag) j[p.name] = p.flag(L);
    else if (p.floatCount() == 3) j[p.name] = vec(p.vec(L));
    else j[p.name] = num(p.real(L));
  };
  // Its parameters, then the geometry they imply that its kind writes down (a rect's corners).
  for (const LightParam& p : k.params) put(p);
  for (const LightParam& p : k.derived) put(p);
  j[k.strength.key] = vec(L.emission);
  j["unit"] = k.strength.unit;
  j["emission"] = k.strength.meaning;
  j["sides"] = k.sides ? k.sides : L.twoSided ? "two-sided" : "one-sided: the normal's side; the back emits nothing";
  // Only the lighting family's twins and references read the scene's lights (ShadeInputs::lights);
  // the environment families light by the map alone, whatever their LightUse default says.
  j["shaded_by_technique"] = t.family == "lighting" && t.lights.shades(L.kind) && !lightHasNoSize(L);
  return j;
}

// The BRDF the technique's reference integrates, read from its parameters (the registry rows'
// names: albedo, f0/specular, roughness, reflectance, exponent); the formula is always given.
json materialJson(const Technique& t, const ParamValues& p) {
  auto has = [&](const char* n) { return t.param(n) != nullptr; };
  json j;
  const bool ggx = has("roughness") && (has("f0") || has("specular")) && t.family != "inspect";
  if (t.quantity == Quantity::Irradiance) {
    j = {{"model", "lambert"}, {"albedo", vec(glm::vec3(1.0f))},
         {"note", "the technique computes irradiance E; the frame shows E / pi, a white Lambert surface"}};
  } else if (ggx) {
    const float r = p.real("roughness");
    j = {{"model", has("albedo") ? "lambert + ggx" : "ggx"}};
    if (has("albedo")) j["diffuse"] = {{"model", "lambert"}, {"albedo", vec(p.vec("albedo"))}, {"brdf", "albedo / pi"}};
    j["specular"] = {{"model", "ggx"}, {"f0", vec(p.vec(has("f0") ? "f0" : "specular"))}, {"roughness", num(r)},
                     {"alpha", num(r * r)}, {"alpha_from_roughness", "alpha = roughness^2"},
                     {"distribution", "D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2) (Walter et al. 2007)"},
                     {"shadowing", "height-correlated Smith: V = 0.5 / (n.l sqrt((n.v)^2 (1 - alpha^2) + alpha^2) + "
                                   "n.v sqrt((n.l)^2 (1 - alpha^2) + alpha^2)) (Heitz 2014)"},
                     {"fresnel", "Schlick: F = F0 + (1 - F0) (1 - v.h)^5"},
                     {"brdf", "D V F (the cosine n.l outside)"}};
    if (has("multiscatter")) j["specular"]["multiscatter"] = p.flag("multiscatter");
  } else if (t.family == "reflection" && has("reflectance")) {
    j = {{"model", "mirror"}, {"reflectance", vec(p.vec("reflectance"))}, {"fresnel", "none (constant reflectance)"}};
  } else if (t.name == "lambert" || t.name == "lambert-directional") {
    j = {{"model", "lambert"}, {"albedo", vec(p.vec("albedo"))}, {"brdf", "albedo / pi"}};
  } else if (t.name == "phong" || t.name == "blinn-phong") {
    j = {{"model", "lambert + normalised " + t.name}, {"albedo", vec(p.vec("albedo"))},
         {"specular", vec(p.vec("specular"))}, {"exponent", num(p.real("exponent"))}};
  } else {
    j = {{"model", "technique-specific"}, {"note", "see the formula"}};
  }
  if (has("ambient_reflectance") && has("ambient_radiance") && !has("ambient_from_env"))
    j["ambient_term"] = {{"added", vec(p.vec("ambient_reflectance") * p.vec("ambient_radiance"))},
                         {"note", "constant radiance c_amb L_A added to every surface pixel"}};
  j["formula"] = t.formula;
  json ps = json::object();
  for (const ParamSpec& s : t.params) ps[s.name] = formatValue(s, p.all().at(s.name));
  j["parameters"] = ps;
  return j;
}

}  // namespace

json sceneJson(const LabConfig& c, const Technique& t) {
  json j = {{"schema", "shadelab-scene/1"},
            {"config", c.path},
            {"technique", t.name},
            {"frame", {{"handedness", "right"}, {"up", vec(conv::kUp)}, {"units", "metres, degrees, radiance in W/(m^2 sr)"}}},
            {"output", {{"quantity", "linear radiance per pixel, RGB in the environment file's primaries"},
                        {"display", {{"exposure_ev", num(c.output.exposure)}, {"tonemap", toneMapName(c.output.tonemap)},
                                     {"then", "sRGB"}}}}},
            {"camera", cameraJson(c)},
            {"object", objectJson(c.sceneObject())},
            {"environment", environmentJson(c, t)}};
  json lights = json::array();
  for (const Light& L : c.lights) lights.push_back(lightJson(L, t));
  j["lights"] = lights;
  j["lights_drawn"] = c.drawLights;
  j["material"] = materialJson(t, c.params.at(t.name));
  return j;
}

namespace {

int runScene(const SceneFlags& f, bool asJson) {
  if (!asJson) throw Error("scene writes JSON only: give --json");
  const LabConfig c = f.load();
  if (c.technique == "all") throw Error("scene takes one technique (--technique NAME): the material is the technique's");
  std::cout << sceneJson(c, findTechnique(c.technique)).dump(2) << "\n";
  return 0;
}

}  // namespace

void addSceneCommand(CLI::App& app, Subcommands& out) {
  auto* c = app.add_subcommand("scene", "the config's scene written down (schema shadelab-scene/1, docs/scene.md): camera, "
                                        "object, environment, lights, the technique's material");
  auto f = std::make_shared<SceneFlags>();
  auto asJson = std::make_shared<bool>(false);
  f->add(c, false);
  c->add_flag("--json", *asJson, "print the scene as JSON (the only form)");
  out.push_back({c, [f, asJson] { return runScene(*f, *asJson); }});
}

}  // namespace shadelab::cli
