// The classroom app's Dear ImGui panel: every control is generated from the registry (families,
// techniques, ParamSpec types, ranges, units, defaults), so a new technique needs no app code.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "classroom/view_app.h"
#include "config/config_keys.h"
#include "core/colormap.h"
#include "core/error.h"

namespace shadelab::classroom {
namespace {

const ImVec4 kRed(1.0f, 0.45f, 0.4f, 1.0f), kGreen(0.5f, 0.9f, 0.5f, 1.0f), kDim(0.65f, 0.65f, 0.7f, 1.0f);

// A slider over a config key's span (config_keys.cpp: its comfortable span where it states one).
bool keySlider(const char* label, const std::string& key, float* v, const char* format) {
  const ConfigKey& k = configKey(key);
  return ImGui::SliderFloat(label, v, float(k.sliderMin()), float(k.sliderMax()), format);
}

std::string label(const ParamSpec& p) { return p.unit.empty() ? p.name : p.name + " (" + p.unit + ")"; }

void tooltip(const ParamSpec& p) {
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s\nrange %s, default %s", p.help.c_str(), p.rangeText().c_str(), formatValue(p.def).c_str());
}

// One control for one parameter, by its type; true when the value changed.
bool paramControl(const ParamSpec& p, ParamValue& v) {
  const std::string l = label(p);
  bool changed = false;
  switch (p.type) {
    case ParamType::Float: {
      float& f = std::get<float>(v);
      const bool wide = p.max - p.min > 100.0;  // e.g. [0, 1e6] W/m^2: a log slider
      changed = ImGui::SliderFloat(l.c_str(), &f, float(p.min), float(p.max), "%.4g",
                                   ImGuiSliderFlags_AlwaysClamp | (wide ? ImGuiSliderFlags_Logarithmic : 0));
      break;
    }
    case ParamType::Int:
      changed = ImGui::SliderInt(l.c_str(), &std::get<int>(v), int(p.min), int(p.max), "%d", ImGuiSliderFlags_AlwaysClamp);
      break;
    case ParamType::Bool: changed = ImGui::Checkbox(l.c_str(), &std::get<bool>(v)); break;
    case ParamType::Color: {
      glm::vec3& c = std::get<glm::vec3>(v);
      const ImGuiColorEditFlags hdr = p.max > 1.0 ? ImGuiColorEditFlags_HDR : 0;
      changed = ImGui::ColorEdit3(l.c_str(), &c.x, ImGuiColorEditFlags_Float | hdr);
      c = glm::clamp(c, glm::vec3(float(p.min)), glm::vec3(float(p.max)));
      break;
    }
    case ParamType::Choice: {
      int& i = std::get<int>(v);
      if (ImGui::BeginCombo(l.c_str(), p.choices.at(size_t(std::clamp(i, 0, int(p.choices.size()) - 1))).c_str())) {
        for (int k = 0; k < int(p.choices.size()); ++k)
          if (ImGui::Selectable(p.choices[size_t(k)].c_str(), k == i)) i = k, changed = true;
        ImGui::EndCombo();
      }
      break;
    }
    case ParamType::Direction: {
      glm::vec3& d = std::get<glm::vec3>(v);
      glm::vec3 edit = d;
      if (ImGui::DragFloat3(l.c_str(), &edit.x, 0.01f, -1.0f, 1.0f, "%.3f") && glm::length(edit) > 1e-4f)
        d = glm::normalize(edit), changed = true;  // a direction is normalised when used
      break;
    }
  }
  tooltip(p);
  return changed;
}

}  // namespace

void ViewApp::drawPanel() {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(float(ui_.panelWidth), ImGui::GetIO().DisplaySize.y));
  ImGui::Begin("shadelab", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::PushItemWidth(200);
  panelLesson();
  panelTechnique();
  panelParameters();
  panelAB();
  panelScene();
  panelLights();
  panelDisplay();
  panelFigures();
  ImGui::Separator();
  ImGui::TextColored(kDim, "config %s", options_.config.c_str());
  ImGui::TextColored(kDim, "(saved edits reload; GLSL files recompile)");
  ImGui::PushStyleColor(ImGuiCol_Text, kDim);
  ImGui::TextWrapped("%s", status_.device.c_str());
  ImGui::PopStyleColor();
  if (!status_.lastScreenshot.empty()) ImGui::TextColored(kDim, "wrote %s", status_.lastScreenshot.c_str());
  ImGui::TextColored(kDim, "H or F1: help");
  ImGui::PopItemWidth();
  ImGui::End();
}

// The technique chooser (grouped by family, registry order), its summary, formula and errors.
void ViewApp::panelTechnique() {
  const Technique& t = state_.current();
  if (ImGui::BeginCombo("technique", t.name.c_str())) {
    std::vector<std::string> families;
    for (const Technique& x : techniques())
      if (std::find(families.begin(), families.end(), x.family) == families.end()) families.push_back(x.family);
    for (const std::string& f : families) {
      ImGui::TextDisabled("%s", f.c_str());
      for (size_t i = 0; i < techniques().size(); ++i)
        if (techniques()[i].family == f) {
          ImGui::Indent();
          if (ImGui::Selectable(techniques()[i].name.c_str(), i == state_.technique)) selectTechnique(i);
          ImGui::Unindent();
        }
    }
    ImGui::EndCombo();
  }
  ImGui::TextColored(kDim, "%s  |  %s", t.family.c_str(), quantityName(t.quantity));
  ImGui::TextWrapped("%s", t.summary.c_str());
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.85f, 0.55f, 1.0f));
  ImGui::TextWrapped("%s", t.formula);
  ImGui::PopStyleColor();

  for (const std::string* e : {&status_.configError, &status_.shaderError, &status_.envError})
    if (!e->empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, kRed);
      ImGui::TextWrapped("%s", e->c_str());
      ImGui::PopStyleColor();
    }

}

// A|B: technique B beside A, with its own parameters (B = A: one technique, two parameter sets).
void ViewApp::panelAB() {
  if (!ImGui::CollapsingHeader("A|B comparison", state_.abMode ? ImGuiTreeNodeFlags_DefaultOpen : 0)) return;
  if (ImGui::Checkbox("A|B: B in the reference view, A - B in the error view", &state_.abMode)) state_.changed(false);
  if (!state_.abMode) return;
  const Technique& b = state_.currentB();
  if (ImGui::BeginCombo("technique B", b.name.c_str())) {
    for (size_t i = 0; i < techniques().size(); ++i)
      if (ImGui::Selectable(techniques()[i].name.c_str(), i == state_.techniqueB)) state_.techniqueB = i, state_.changed(false);
    ImGui::EndCombo();
  }
  ParamValues& values = state_.paramsB.at(b.name);
  for (const ParamSpec& p : b.params) {
    ParamValue v = values.all().at(p.name);
    ImGui::PushID(("B." + p.name).c_str());
    if (paramControl(p, v)) values.set(p.name, v), state_.changed(false);
    ImGui::PopID();
  }
  if (ImGui::Button("B = A's parameters")) values = state_.params.at(b.name), state_.changed(false);
}

// One control per parameter, generated from the technique's ParamSpecs.
void ViewApp::panelParameters() {
  const Technique& t = state_.current();
  if (ImGui::CollapsingHeader("parameters", ImGuiTreeNodeFlags_DefaultOpen)) {
    ParamValues& values = state_.params.at(t.name);
    for (const ParamSpec& p : t.params) {
      ParamValue v = values.all().at(p.name);
      ImGui::PushID(p.name.c_str());
      if (paramControl(p, v)) values.set(p.name, v), state_.changed(!p.shadingOnly);
      ImGui::PopID();
    }
    if (!t.params.empty() && ImGui::Button("defaults")) {
      values = ParamValues(t.params);
      state_.changed(true);
    }
    // A signed colour map's legend (sh-basis: blue -max |Y| .. white 0 .. red +max |Y|).
    if (const auto it = shown_.pre.floats.find("u_shMax"); it != shown_.pre.floats.end()) {
      const float scale = values.all().count("scale") ? std::get<float>(values.all().at("scale")) : 0.0f;
      const float range = scale > 0 ? scale : it->second;
      ImDrawList* dl = ImGui::GetWindowDrawList();
      const ImVec2 at = ImGui::GetCursorScreenPos();
      const float w = 300, h = 14;
      for (int i = 0; i < 60; ++i) {
        const glm::vec3 a = divergingSrgb(-1.0f + 2.0f * i / 60.0f), b = divergingSrgb(-1.0f + 2.0f * (i + 1) / 60.0f);
        dl->AddRectFilledMultiColor(ImVec2(at.x + w * i / 60, at.y), ImVec2(at.x + w * (i + 1) / 60, at.y + h),
                                    ImGui::GetColorU32(ImVec4(a.r, a.g, a.b, 1)), ImGui::GetColorU32(ImVec4(b.r, b.g, b.b, 1)),
                                    ImGui::GetColorU32(ImVec4(b.r, b.g, b.b, 1)), ImGui::GetColorU32(ImVec4(a.r, a.g, a.b, 1)));
      }
      ImGui::Dummy(ImVec2(w, h));
      ImGui::Text("%-+10.4g %12s %+18.4g", -range, "0", range);
      ImGui::TextColored(kDim, "legend: the signed value (eval prints it); tonemap clamp, EV 0 shows it exactly");
    }
  }

}

void ViewApp::panelScene() {
  if (ImGui::CollapsingHeader("scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (ObjectKind k : {ObjectKind::Sphere, ObjectKind::Plane, ObjectKind::Torus}) {
      if (k != ObjectKind::Sphere) ImGui::SameLine();
      if (ImGui::RadioButton(objectKindName(k), state_.object == k)) state_.object = k, state_.changed(false);
    }
    if (keySlider("fov y (degrees)", "camera.fov_y", &state_.fovY, "%.1f")) state_.changed(false);
    auto tryEnv = [&](const std::string& f, float rot, float ev) {
      try {
        state_.loadEnv(f, rot, ev);
        status_.envError.clear();
      } catch (const Error& e) {
        status_.envError = e.what();
      }
    };
    const std::string current = std::filesystem::path(state_.envFile).filename().string();
    if (ImGui::BeginCombo("environment", current.c_str())) {
      for (const std::string& f : shippedEnvironments())
        if (ImGui::Selectable(std::filesystem::path(f).filename().string().c_str(), f == state_.envFile))
          tryEnv(f, state_.envRotation, state_.envExposure);
      ImGui::EndCombo();
    }
    ImGui::InputText("##envpath", &ui_.envPath);
    ImGui::SameLine();
    if (ImGui::Button("load file")) tryEnv(ui_.envPath, state_.envRotation, state_.envExposure);
    float rot = state_.envRotation, ev = state_.envExposure;
    keySlider("env rotation (deg)", "environment.rotation", &rot, "%.0f");
    if (ImGui::IsItemDeactivatedAfterEdit()) tryEnv(state_.envFile, rot, state_.envExposure);
    keySlider("env exposure (EV)", "environment.exposure", &ev, "%.1f");
    if (ImGui::IsItemDeactivatedAfterEdit()) tryEnv(state_.envFile, state_.envRotation, ev);
    // Band limit (scene/band_limit.h): the map as its SH reconstruction, background and mirrors.
    int order = state_.envShOrder, window = int(state_.envShWindow);
    ImGui::SliderInt("env SH order (0: off)", &order, int(configKey("environment.sh_order").min),
                     int(configKey("environment.sh_order").max));
    const bool orderEdited = ImGui::IsItemDeactivatedAfterEdit();
    const bool windowEdited = ImGui::Combo("env SH window", &window, "none\0hann\0lanczos\0");
    if (orderEdited || windowEdited) {
      state_.envShOrder = order, state_.envShWindow = sh::Window(window);
      tryEnv(state_.envFile, state_.envRotation, state_.envExposure);
    }
  }

}

void ViewApp::panelDisplay() {
  if (ImGui::CollapsingHeader("display and views", ImGuiTreeNodeFlags_DefaultOpen)) {
    keySlider("exposure (EV)", "output.exposure", &state_.exposure, "%.1f");
    int tm = int(state_.tonemap);
    if (ImGui::Combo("tone map", &tm, "clamp\0reinhard\0aces\0")) state_.tonemap = ToneMap(tm);
    ImGui::Checkbox("reference [R]", &state_.showReference);
    ImGui::SameLine();
    ImGui::Checkbox("error [E]", &state_.showError);
    ImGui::SameLine();
    if (ImGui::Button("camera [C]")) state_.resetCamera();
    ImGui::Checkbox("draw every frame (timing)", &state_.continuous);
  }

}

void ViewApp::panelFigures() {
  const Technique& t = state_.current();
  if (ImGui::CollapsingHeader("figures", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (status_.renderMs > 0) ImGui::Text("technique render %.2f ms (median, glFinish)", status_.renderMs);
    else ImGui::TextColored(kDim, "technique render: not timed yet (draw every frame)");
    ImGui::Text("frame %.2f ms  (%.0f fps)", status_.frameMs, status_.frameMs > 0 ? 1000.0 / status_.frameMs : 0.0);
    ImGui::Text("%dx%d, reference (%s) %.0f ms", state_.width, state_.height,
                status_.referenceExact ? "exact, CPU" : "CPU twin", status_.referenceMs);
    const Progress& p = reference_.progress;
    if (p.passes > 0)
      ImGui::Text("  %s pass %d/%d: %zu of %zu pixels%s", p.done ? "done," : "refining,", p.pass, p.passes, p.pixelsDone,
                  p.pixels, p.done || p.estRelError < 0 ? "" : (", preview est. rel. err " + std::to_string(p.estRelError).substr(0, 7)).c_str());
    // The pass being computed, counted per pixel: a slow reference's pass takes seconds.
    if (const LiveProgress l = reference_.render.live(); l.running)
      ImGui::Text("  computing pass %d/%d: %zu of %zu pixels, %.1f s", l.pass, l.passes, l.passDone, l.passPixels, l.ms / 1000);
    if (status_.diff) {
      const DiffStats& d = *status_.diff;
      const bool stale = status_.diffVersion != state_.version;
      ImGui::TextColored(stale ? kDim : ImVec4(1, 1, 1, 1), "%s%s:", state_.abMode ? ("A vs B (" + state_.currentB().name + ")").c_str() : "vs reference",
                         stale ? " (updating)" : !reference_.progress.done ? " (preview)" : "");
      ImGui::Text("  over %zu object pixels", d.pixels);
      ImGui::Text("  rel RMSE %.3g   RMSE %.3g", d.relRmse, d.rmse);
      ImGui::Text("  p99 rel %.3g   max rel %.3g", d.p99Rel, d.maxRel);
      ImGui::Text("  max %.3g at (%d, %d) = %.3g of the peak", d.maxAbs, d.maxX, d.maxY, d.maxAbsOverPeak);
      ImGui::Text("  display RMSE %.3g, max %.3g (8-bit codes)", d.displayRmse, d.displayMax);
      ImGui::Text("  outliers (>2%%) %.3g%%", 100 * d.outlierFraction);
      // Where the method has no meaning (technique.h: DomainCase), as compare prints it.
      for (const auto& [line, limit] : status_.outside) ImGui::TextColored(limit ? kDim : kRed, "%s", line.c_str());
      if (!status_.referenceExact && !state_.abMode) {
        // The one rule (core/diff.h), with the tolerance of the branch being shown.
        const Tolerance& tol = t.toleranceFor(state_.params.at(t.name));
        const Verdict v = tol.accepts(d);
        ImGui::TextColored(v.accepted() ? kGreen : kRed, "  %s: tolerance rel RMSE %.3g, p99 rel %.3g, outliers %.3g%%",
                           v.accepted() ? "PASS" : "FAIL", tol.relRmse, tol.p99Rel, 100 * tol.outlierFraction);
        if (!v.accepted()) ImGui::TextColored(kRed, "    %s", v.why().c_str());
      }
    }
  }
}

void ViewApp::drawHelp() {
  if (!state_.showHelp) return;
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f + ui_.panelWidth * 0.5f, io.DisplaySize.y * 0.5f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.9f);
  ImGui::Begin("help", &state_.showHelp, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  const char* keys[][2] = {{"N / Right", "next technique"},      {"P / Left", "previous technique"},
                           {"R", "toggle the reference view"},   {"E", "toggle the error view"},
                           {"C", "reset the camera to the config's"}, {"A / D", "orbit 15 degrees"},
                           {"+ / -", "zoom in / out"}, {"S / F12", "screenshot (shadelab-view-N.png)"},
                           {"left drag", "orbit about the target"}, {"wheel", "zoom"},
                           {"] / PgDn", "next lesson (config/lessons)"}, {"[ / PgUp", "previous lesson"},
                           {"H / F1", "this help"},               {"Q / Esc", "quit"}};
  for (const auto& k : keys) {
    ImGui::TextColored(ImVec4(0.95f, 0.85f, 0.55f, 1), "%-10s", k[0]);
    ImGui::SameLine(110);
    ImGui::TextUnformatted(k[1]);
  }
  ImGui::Separator();
  ImGui::TextWrapped("Views: technique (GPU) | reference (%s) | error: Turbo map of log10 relative error, 1e-5 (left "
                     "of the scale bar) to 1 (right).",
                     state_.current().reference ? "exact integration on the CPU" : "the C++ twin on the CPU");
  ImGui::End();
}

void ViewApp::drawLabels() {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const Layout l = layout();
  const ImU32 white = IM_COL32(235, 235, 235, 255), dim = IM_COL32(160, 160, 170, 255);
  const float toImGui = 1.0f / pixelScale();  // the layout is in framebuffer pixels
  // Each label clipped to its view's width, so a long one (a reference's progress) never runs
  // into the next view's.
  auto text = [&](const Rect& r, ImU32 c, const std::string& s) {
    const ImVec2 at(r.x * toImGui, (r.y - kLabel + 3) * toImGui);
    dl->PushClipRect(ImVec2(at.x, at.y - 2), ImVec2((r.x + r.w - 4) * toImGui, r.y * toImGui), true);
    dl->AddText(at, c, s.c_str());
    dl->PopClipRect();
  };
  char buf[256], ms[32] = "";
  if (status_.renderMs > 0) std::snprintf(ms, sizeof ms, "%.2f ms", status_.renderMs);
  std::snprintf(buf, sizeof buf, "%s (GPU)  %s%s", state_.current().name.c_str(), ms, l.scale < 1 ? "  [scaled]" : "");
  text(l.technique, white, buf);
  const bool stale = reference_.version != state_.version;
  // The progressive reference: its pass, pixels computed and the preview's estimated error.
  char prog[160] = "";
  const Progress& p = reference_.progress;
  const LiveProgress live = reference_.render.live();
  if (live.running && live.pass > 0 && (p.passes == 0 || stale))  // no estimate of this state yet
    std::snprintf(prog, sizeof prog, "  pass %d/%d: %.0f%%", live.pass, live.passes,
                  100.0 * double(live.passDone) / double(std::max<size_t>(live.passPixels, 1)));
  else if (p.passes > 0 && !p.done)
    std::snprintf(prog, sizeof prog, "  pass %d/%d, %.0f%% of pixels%s", p.pass, p.passes,
                  100.0 * double(p.pixelsDone) / double(std::max<size_t>(p.pixels, 1)),
                  p.estRelError >= 0 ? (", est. err " + std::to_string(p.estRelError).substr(0, 6)).c_str() : "");
  if (state_.showReference) {
    if (state_.abMode)
      std::snprintf(buf, sizeof buf, "B: %s (CPU twin)  %.0f ms%s%s", state_.currentB().name.c_str(), status_.referenceMs, prog,
                    stale ? "  updating..." : "");
    else
      std::snprintf(buf, sizeof buf, "reference (%s)  %.0f ms%s%s", status_.referenceExact ? "exact" : "CPU twin",
                    status_.referenceMs, prog, stale ? "  updating..." : "");
    text(l.reference, stale ? dim : white, buf);
  }
  if (state_.showError) {
    std::string s = state_.abMode ? "A vs B: log10 rel. diff. -5..0" : "error: log10 rel. err. -5..0";
    if (status_.diff) {
      std::snprintf(buf, sizeof buf, "  rel RMSE %.3g  max %.3g", status_.diff->relRmse, status_.diff->maxAbs);
      s += buf;
    }
    text(l.error, stale ? dim : white, s);
  }
}

}  // namespace shadelab::classroom
