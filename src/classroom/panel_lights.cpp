// The lights section of the classroom app: add, remove and edit the scene's lights, drag the
// selected one in the picture (right button), move it along its arc (, and .) and see where the
// seed's E = pi r^2/d^2 L cos(theta) breaks; saved into the config only on request.
#include <imgui.h>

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
  if (selectedLight_ < 0 || selectedLight_ >= int(state_.lights.size())) return;
  glm::vec3 p, n;
  arcPoint(state_, p, n);
  moveOnArc(state_.lights[size_t(selectedLight_)], p, n, deltaDeg);
  lightsEdited_ = true;
  state_.changed(false);
}

void ViewApp::dragSelectedLight(float dxPixels, float dyPixels) {
  if (selectedLight_ < 0 || selectedLight_ >= int(state_.lights.size())) return;
  Light& L = state_.lights[size_t(selectedLight_)];
  const Camera cam{state_.orbit.position(), state_.orbit.target, state_.fovY};
  const CameraFrame f = cameraFrame(cam, state_.width, state_.height);
  // One pixel at the light's depth (the views are shown about one to one).
  const float metresPerPixel = glm::length(L.position - f.origin) * 2.0f * f.tanHalfFov / float(state_.height);
  L.position += metresPerPixel * (dxPixels * f.right - dyPixels * f.up);
  lightsEdited_ = true;
  state_.changed(false);
}

void ViewApp::panelLights() {
  if (!ImGui::CollapsingHeader("lights", ImGuiTreeNodeFlags_DefaultOpen)) return;
  std::vector<Light>& lights = state_.lights;
  bool changed = false;
  if (ImGui::Checkbox("draw lights in the picture", &state_.drawLights)) changed = true;
  for (int i = 0; i < int(lights.size()); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%d: %s##light%d", i + 1, lightKindName(lights[size_t(i)].kind), i);
    if (i % 4) ImGui::SameLine();
    if (ImGui::Selectable(name, selectedLight_ == i, 0, ImVec2(80, 0))) selectedLight_ = i;
  }
  if (lights.size() < size_t(kMaxLights)) {
    if (ImGui::Button("add sphere")) {
      Light L;
      L.kind = LightKind::Sphere, L.position = {1.5f, 1.5f, 1.0f}, L.radius = 0.3f, L.emission = glm::vec3(8.0f);
      lights.push_back(L), selectedLight_ = int(lights.size()) - 1, changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("add disc")) {
      Light L;
      L.kind = LightKind::Disc, L.position = {0.0f, 2.0f, 0.5f}, L.radius = 0.4f, L.direction = {0, -1, 0};
      L.emission = glm::vec3(4.0f);
      lights.push_back(L), selectedLight_ = int(lights.size()) - 1, changed = true;
    }
  }
  if (selectedLight_ >= 0 && selectedLight_ < int(lights.size())) {
    Light& L = lights[size_t(selectedLight_)];
    ImGui::SameLine();
    if (ImGui::Button("remove")) {
      lights.erase(lights.begin() + selectedLight_);
      selectedLight_ = std::min(selectedLight_, int(lights.size()) - 1);
      changed = true;
    } else {
      int kind = int(L.kind);
      if (ImGui::Combo("kind", &kind, "point\0directional\0sphere\0disc\0")) L.kind = LightKind(kind), changed = true;
      if (L.kind == LightKind::Directional) {
        glm::vec3 d = L.direction;
        if (ImGui::DragFloat3("direction (to light)", &d.x, 0.01f, -1, 1, "%.3f") && glm::length(d) > 1e-4f)
          L.direction = glm::normalize(d), changed = true;
      } else {
        changed |= ImGui::DragFloat3("position (m)", &L.position.x, 0.02f, -50, 50, "%.3f");
      }
      if (L.kind == LightKind::Sphere || L.kind == LightKind::Disc)
        changed |= ImGui::DragFloat("radius (m)", &L.radius, 0.005f, 0.0f, 10.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
      if (L.kind == LightKind::Disc) {
        glm::vec3 d = L.direction;
        if (ImGui::DragFloat3("normal (lit side)", &d.x, 0.01f, -1, 1, "%.3f") && glm::length(d) > 1e-4f)
          L.direction = glm::normalize(d), changed = true;
      }
      const char* unit = L.kind == LightKind::Point ? "intensity (W/sr)" : L.kind == LightKind::Directional ? "irradiance (W/m^2)" : "radiance (W/(m^2 sr))";
      if (ImGui::DragFloat3(unit, &L.emission.x, 0.05f, 0.0f, 1e6f, "%.3g", ImGuiSliderFlags_AlwaysClamp)) changed = true;
      // The seed against the exact irradiance at the object's top, for this light alone.
      if (L.kind == LightKind::Sphere) {
        glm::vec3 p, n, l;
        arcPoint(state_, p, n);
        const ArcPlace a = arcPlace(L, p, n);
        const glm::vec3 el = lightCentreIrradiance(L, p, n, l);
        const double seed = el.g * std::max(0.0f, glm::dot(n, l));
        const std::vector<Light> one{L};
        const double exact = referenceIrradiance(one, glm::dvec3(p), glm::dvec3(n), GaussLegendre(kReferenceOrder)).g;
        ImGui::Text("at the top: theta %.1f deg, d %.2f m", a.thetaDeg, a.distance);
        if (exact > 0)
          ImGui::Text("E seed %.4g, exact %.4g: %+.1f%%", seed, exact, 100.0 * (seed - exact) / exact);
        else
          ImGui::Text("E seed %.4g, exact 0 (below the horizon)", seed);
        ImGui::TextDisabled(", / .: move it along its arc (5 deg); right drag: move it");
      }
    }
  }
  if (changed) lightsEdited_ = true, state_.changed(false);
  if (lightsEdited_) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.4f, 1.0f), "edited (not saved)");
  if (ImGui::Button("save lights to the config")) {
    try {
      saveLightsToConfig(options_.config, lights);
      lightsEdited_ = false;
      status_.configError.clear();
    } catch (const Error& e) {
      status_.configError = e.what();
    }
  }
}

}  // namespace shadelab::classroom
