#include "classroom/lights_edit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.h"

namespace shadelab::classroom {
namespace {
std::string vec(glm::vec3 v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.6g, %.6g, %.6g]", v.x, v.y, v.z);
  return b;
}
}  // namespace

std::string lightsToml(const std::vector<Light>& lights) {
  std::ostringstream o;
  for (const Light& L : lights) {
    const LightKindSpec& spec = lightKindSpec(L.kind);
    const float s = std::max({L.emission.r, L.emission.g, L.emission.b});
    const glm::vec3 color = s > 0 ? L.emission / s : glm::vec3(1.0f);
    o << "[[lights]]\nkind = \"" << spec.name << "\"\n";
    // Each parameter as the config reads it (config/config.cpp: readLight).
    for (const LightParam& p : spec.params) {
      o << p.name << " = ";
      switch (p.type) {
        case LightParam::Type::Point:
        case LightParam::Type::Vector:
        case LightParam::Type::Direction: o << vec(p.vec(L)); break;
        case LightParam::Type::Length:
        case LightParam::Type::Angle: o << p.real(L); break;
        case LightParam::Type::Flag: o << (p.flag(L) ? "true" : "false"); break;
        case LightParam::Type::Points:
          o << "[";
          for (size_t i = 0; i < L.vertices.size(); ++i) o << (i ? ", " : "") << vec(L.vertices[i]);
          o << "]";
          break;
      }
      o << "\n";
    }
    o << "color = " << vec(color) << "\n";
    o << spec.strength.key << " = " << s << "\n";
  }
  return o.str();
}

void saveLightsToConfig(const std::string& path, const std::vector<Light>& lights) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the config to save the lights");
  static const std::regex lightsHeader(R"(^\s*\[\[\s*lights\s*\]\].*)"), anyHeader(R"(^\s*\[.*)"),
      rootLights(R"(^\s*lights\s*=.*)");
  std::string line, kept;
  bool inLights = false, seenTable = false;
  while (std::getline(in, line)) {
    if (std::regex_match(line, lightsHeader)) { inLights = true, seenTable = true; continue; }
    if (std::regex_match(line, anyHeader)) inLights = false, seenTable = true;
    if (inLights) continue;
    if (!seenTable && std::regex_match(line, rootLights)) continue;
    kept += line + "\n";
  }
  while (kept.size() >= 2 && kept.substr(kept.size() - 2) == "\n\n") kept.pop_back();
  kept += "\n# lights saved from shadelab view\n";
  kept += lights.empty() ? "" : lightsToml(lights);
  // No [[lights]] means the default rig: an empty list must be written as a root key, first.
  if (lights.empty()) kept = "lights = []\n" + kept;
  const std::string tmp = path + ".saving";
  {
    std::ofstream out(tmp);
    if (!(out << kept)) throw Error(tmp + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path + ": cannot replace (" + ec.message() + ")");
}

ArcPlace arcPlace(const Light& L, glm::vec3 p, glm::vec3 n) {
  const glm::vec3 v = L.position - p;
  const float d = glm::length(v);
  if (d <= 0) return {0, 0};
  return {glm::degrees(std::acos(std::clamp(glm::dot(v, glm::normalize(n)) / d, -1.0f, 1.0f))), d};
}

void moveOnArc(Light& L, glm::vec3 p, glm::vec3 n, float deltaDeg) {
  n = glm::normalize(n);
  const glm::vec3 v = L.position - p;
  const float d = glm::length(v);
  if (d <= 0) return;
  // The arc's plane: n and the light's horizontal direction (+X when it is straight above).
  glm::vec3 h = v - glm::dot(v, n) * n;
  if (glm::length(h) < 1e-6f * d) h = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) - n.x * n : glm::vec3(0, 0, 1) - n.z * n;
  h = glm::normalize(h);
  const float theta = glm::radians(std::clamp(arcPlace(L, p, n).thetaDeg + deltaDeg, 0.0f, 180.0f));
  moveLight(L, p + d * (std::cos(theta) * n + std::sin(theta) * h) - L.position);  // every point of it along
}

}  // namespace shadelab::classroom
