// The lights section of the classroom app: add, remove and edit the scene's lights, drag the
// selected one in the picture (right button), move it along its arc (, and .) and see where the
// seed's E = pi r^2/d^2 L cos(theta) breaks; saved into the config only on request.
#include <imgui.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "classroom/lights_edit.h"
#include "classroom/view_app.h"
#include "core/error.h"

namespace shadelab::classroom {

// The point the arc figures are for: the object's top (normal +Y), where the seed is taught.
static void arcPoint(const LabState& s, glm::vec3& p, glm::vec3& n) {
  const SceneObject& o = s.config.objects.at(s.object);
  n = glm::vec3(0, 1, 0);
  p = o.kind == ObjectKind::Sphere ? o.center + glm::vec3(0, o.radius, 0)
      : o.kind == ObjectKind::Torus ? o.center + glm::vec3(o.radius, o.minorRadius, 0)
                                    : o.center;
}

void ViewApp::moveSelectedLightOnArc(float deltaDeg) {
  if (ui_.selectedLight < 0 || ui_.selectedLight >= int(state_.lights.size())) return;
  glm::vec3 p, n;
  arcPoint(state_, p, n);
  moveOnArc(state_.lights[size_t(ui_.selectedLight)], p, n, deltaDeg);
  ui_.lightsEdited = true;
  state_.changed(false);
}

void ViewApp::dragSelectedLight(float dxPixels, float dyPixels) {
  if (ui_.selectedLight < 0 || ui_.selectedLight >= int(state_.lights.size())) return;
  Light& L = state_.lights[size_t(ui_.selectedLight)];
  const Camera cam{state_.orbit.position(), state_.orbit.target, state_.fovY};
  const CameraFrame f = cameraFrame(cam, state_.width, state_.height);
  // One pixel at the light's depth (the views are shown about one to one).
  const float metresPerPixel = glm::length(L.position - f.origin) * 2.0f * f.tanHalfFov / float(state_.height);
  moveLight(L, metresPerPixel * (dxPixels * f.right - dyPixels * f.up));
  ui_.lightsEdited = true;
  state_.changed(false);
}

namespace {
using Type = LightParam::Type;
bool hasType(const LightKindSpec& k, std::initializer_list<Type> types) {
  for (const LightParam& p : k.params)
    if (std::find(types.begin(), types.end(), p.type) != types.end()) return true;
  return false;
}

// One control per parameter of the light's kind (scene/lights.h: LightParam), with its unit and
// help; the centre (the position) is moved as a whole by the caller's "centre" control.
bool paramControls(Light& L) {
  bool changed = false;
  for (const LightParam& p : lightKindSpec(L.kind).params) {
    const std::string label = std::string(p.name) + (*p.unit() ? std::string(" (") + p.unit() + ")" : "");
    switch (p.type) {
      case Type::Point:
        if (p.sets(&Light::position)) continue;
        changed |= ImGui::DragFloat3(label.c_str(), p.floats(L), 0.02f, -50, 50, "%.3f");
        break;
      case Type::Vector: changed |= ImGui::DragFloat3(label.c_str(), p.floats(L), 0.01f, -10, 10, "%.3f"); break;
      case Type::Direction: {
        glm::vec3 d = p.vec(L);
        if (ImGui::DragFloat3(label.c_str(), &d.x, 0.01f, -1, 1, "%.3f") && glm::length(d) > 1e-4f)
          p.setVec(L, glm::normalize(d)), changed = true;
        break;
      }
      case Type::Length:
        changed |= ImGui::DragFloat(label.c_str(), p.floats(L), 0.005f, float(p.min), std::min(float(p.max), 10.0f), "%.3f",
                                    ImGuiSliderFlags_AlwaysClamp);
        break;
      case Type::Angle:
        changed |= ImGui::DragFloat(label.c_str(), p.floats(L), 0.25f, float(p.min), float(p.max), "%.1f", ImGuiSliderFlags_AlwaysClamp);
        break;
      case Type::Flag: {
        bool on = p.flag(L);
        if (ImGui::Checkbox(label.c_str(), &on)) p.setFlag(L, on), changed = true;
        break;
      }
      case Type::Points:
        ImGui::Text("%s: %zu points (move, turn and resize it below)", p.name, L.vertices.size());
        break;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.help);
  }
  return changed;
}
}  // namespace

void ViewApp::panelLights() {
  if (!ImGui::CollapsingHeader("lights", ImGuiTreeNodeFlags_DefaultOpen)) return;
  std::vector<Light>& lights = state_.lights;
  bool changed = false;
  if (ImGui::Checkbox("draw lights in the picture", &state_.drawLights)) changed = true;
  for (int i = 0; i < int(lights.size()); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%d: %s##light%d", i + 1, lightKindName(lights[size_t(i)].kind), i);
    if (i % 4) ImGui::SameLine();
    if (ImGui::Selectable(name, ui_.selectedLight == i, 0, ImVec2(80, 0))) ui_.selectedLight = i;
  }
  if (lights.size() < size_t(kMaxLights)) {
    ImGui::TextUnformatted("add:");
    for (const LightKindSpec* k : lightKinds()) {
      ImGui::SameLine();
      if (ImGui::SmallButton(k->name)) {
        lights.push_back(exampleLight(k->kind)), ui_.selectedLight = int(lights.size()) - 1, changed = true;
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", k->summary);
    }
  }
  if (ui_.selectedLight >= 0 && ui_.selectedLight < int(lights.size())) {
    Light& L = lights[size_t(ui_.selectedLight)];
    const Light before = L;
    if (ImGui::Button("remove")) {
      lights.erase(lights.begin() + ui_.selectedLight);
      ui_.selectedLight = std::min(ui_.selectedLight, int(lights.size()) - 1);
      changed = true;
    } else {
      const LightKindSpec& spec = lightKindSpec(L.kind);
      ImGui::SameLine();
      ImGui::TextDisabled("%s", spec.summary);
      bool edited = false;
      if (hasType(spec, {Type::Point, Type::Points})) {
        glm::vec3 c = L.position;
        if (ImGui::DragFloat3("centre (m)", &c.x, 0.02f, -50, 50, "%.3f")) moveLight(L, c - L.position), edited = true;
      }
      edited |= paramControls(L);
      if (hasType(spec, {Type::Vector, Type::Direction, Type::Points})) {
        const glm::vec3 up(0, 1, 0);
        const glm::vec3 side = glm::length(glm::cross(up, L.direction)) > 1e-3f ? glm::normalize(glm::cross(up, L.direction))
                                                                                 : glm::vec3(1, 0, 0);
        auto turn = [&](glm::vec3 axis, float deg) {
          rotateLight(L, glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(deg), axis)));
          edited = true;
        };
        ImGui::TextUnformatted("turn:");
        ImGui::SameLine();
        if (ImGui::SmallButton("yaw -15")) turn(up, -15);
        ImGui::SameLine();
        if (ImGui::SmallButton("yaw +15")) turn(up, 15);
        ImGui::SameLine();
        if (ImGui::SmallButton("tilt -15")) turn(side, -15);
        ImGui::SameLine();
        if (ImGui::SmallButton("tilt +15")) turn(side, 15);
      }
      if (hasType(spec, {Type::Length, Type::Vector, Type::Points})) {
        ImGui::TextUnformatted("size:");
        ImGui::SameLine();
        if (ImGui::SmallButton("x0.9")) scaleLight(L, 0.9f), edited = true;
        ImGui::SameLine();
        if (ImGui::SmallButton("x1.1")) scaleLight(L, 1.1f), edited = true;
      }
      const std::string unit = std::string(spec.strength.key) + " (" + spec.strength.unit + ")";
      edited |= ImGui::DragFloat3(unit.c_str(), &L.emission.x, 0.05f, 0.0f, 1e6f, "%.3g", ImGuiSliderFlags_AlwaysClamp);
      if (edited) {
        deriveLight(L);
        // An edit the kind refuses (scene/lights.h: checkLight) is undone, and said why.
        if (const std::string why = checkLight(L); !why.empty()) L = before, ui_.lightEditError = why;
        else changed = true, ui_.lightEditError.clear();
      }
      if (!ui_.lightEditError.empty()) ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "not applied: %s", ui_.lightEditError.c_str());
      // The seed against the exact irradiance at the object's top, for this light alone.
      if (hasType(spec, {Type::Point, Type::Points})) {  // it has a place to stand apart from
        glm::vec3 p, n, l;
        arcPoint(state_, p, n);
        const ArcPlace a = arcPlace(L, p, n);
        const glm::vec3 el = lightCentreIrradiance(L, p, n, l);
        const double seed = el.g * std::max(0.0f, glm::dot(n, l));
        const std::vector<Light> one{L};
        const double exact = referenceIrradiance(one, glm::dvec3(p), glm::dvec3(n), GaussLegendre(kReferenceOrder)).g;
        ImGui::Text("at the top: theta %.1f deg, d %.2f m", a.thetaDeg, a.distance);
        if (exact > 0)
          ImGui::Text("E as at its centre %.4g, exact %.4g: %+.1f%%", seed, exact, 100.0 * (seed - exact) / exact);
        else
          ImGui::Text("E as at its centre %.4g, exact 0 (below the horizon)", seed);
        ImGui::TextDisabled(", / .: move it along its arc (5 deg); right drag: move it");
      }
    }
  }
  if (changed) ui_.lightsEdited = true, state_.changed(false);
  if (ui_.lightsEdited) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.4f, 1.0f), "edited (not saved)");
  if (ImGui::Button("save lights to the config")) {
    try {
      saveLightsToConfig(options_.config, lights);
      ui_.lightsEdited = false;
      status_.configError.clear();
    } catch (const Error& e) {
      status_.configError = e.what();
    }
  }
}

}  // namespace shadelab::classroom
