#include "viewer/material_panel.hpp"

#include <string>
#include <vector>

#include <imgui.h>

#include "core/procedural_texture.hpp"
#include "core/relief_mapping.hpp"

namespace moire::viewer {

namespace {

using json = nlohmann::json;

// A combo over an enum's names (core's one list); true when the choice changed.
bool nameCombo(const char* label, json& block, const char* key, const std::vector<std::string>& n,
               const std::string& fallback) {
  const std::string cur = block.contains(key) ? block[key].get<std::string>() : fallback;
  bool changed = false;
  if (ImGui::BeginCombo(label, cur.c_str())) {
    for (const std::string& name : n)
      if (ImGui::Selectable(name.c_str(), name == cur) && name != cur) {
        block[key] = name;
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

bool proceduralWidgets(json& p) {
  bool changed = nameCombo("filter", p, "filter", enumNames(ProceduralFilter{}), "none");
  float scale = p.value("scale", 8.0f);
  if (ImGui::SliderFloat("cells per unit", &scale, 0.25f, 256.0f, "%.2f",
                         ImGuiSliderFlags_Logarithmic)) {
    p["scale"] = scale;
    changed = true;
  }
  return changed;
}

bool reliefWidgets(json& r) {
  bool changed = nameCombo("method", r, "method", enumNames(ReliefMethod{}), "relief");
  // binary_steps is refused by the parser for pom (not used there): dropped with the switch.
  if (changed && r.value("method", std::string("relief")) != "relief") r.erase("binary_steps");
  float scale = r.value("scale", 0.05f);
  if (ImGui::SliderFloat("depth (texture units)", &scale, 0.001f, 0.25f, "%.3f",
                         ImGuiSliderFlags_Logarithmic)) {
    r["scale"] = scale;
    changed = true;
  }
  int linear = r.value("linear_steps", 32);
  if (ImGui::SliderInt("linear steps", &linear, 1, 128)) {
    r["linear_steps"] = linear;
    changed = true;
  }
  if (r.value("method", std::string("relief")) == "relief") {
    int binary = r.value("binary_steps", 6);
    if (ImGui::SliderInt("binary steps", &binary, 0, 16)) {
      r["binary_steps"] = binary;
      changed = true;
    }
  }
  for (const char* key : {"shadow", "silhouette"}) {
    bool on = r.value(key, false);
    if (ImGui::Checkbox(key, &on)) {
      r[key] = on;
      changed = true;
    }
  }
  return changed;
}

}  // namespace

bool materialWidgets(json& doc) {
  if (!doc.contains("materials") || !doc["materials"].is_object()) {
    ImGui::TextDisabled("no materials block in the scene file");
    return false;
  }
  bool changed = false;
  int shown = 0;
  for (auto& [name, m] : doc["materials"].items()) {
    if (!m.is_object()) continue;
    for (const char* kind : {"procedural", "relief"}) {
      if (!m.contains(kind) || !m[kind].is_object()) continue;
      ++shown;
      const std::string label = name + ": " + kind;
      if (!ImGui::TreeNode(label.c_str())) continue;
      ImGui::PushID(label.c_str());
      changed |=
          std::string(kind) == "relief" ? reliefWidgets(m[kind]) : proceduralWidgets(m[kind]);
      ImGui::PopID();
      ImGui::TreePop();
    }
  }
  if (shown == 0) ImGui::TextDisabled("no procedural or relief block in the scene file");
  return changed;
}

}  // namespace moire::viewer
