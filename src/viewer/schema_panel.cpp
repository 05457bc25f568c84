#include "viewer/schema_panel.hpp"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

namespace moire::viewer {

using json = nlohmann::json;
using Type = SceneFieldInfo::Type;

namespace {

std::vector<std::string> splitPath(const std::string& path) {
  std::vector<std::string> out;
  size_t s = 0;
  for (;;) {
    const size_t d = path.find('.', s);
    out.push_back(path.substr(s, d == std::string::npos ? std::string::npos : d - s));
    if (d == std::string::npos) return out;
    s = d + 1;
  }
}

std::string parentOf(const std::string& path) {
  const size_t d = path.rfind('.');
  return d == std::string::npos ? std::string() : path.substr(0, d);
}

std::string leafOf(const std::string& path) {
  const size_t d = path.rfind('.');
  return d == std::string::npos ? path : path.substr(d + 1);
}

// The value the widget shows: the document's, else the schema default, else null (unset).
json currentValue(const json& doc, const SceneFieldInfo& f) {
  if (const json* v = jsonAt(doc, f.path)) return *v;
  if (!f.defaultJson.empty()) return json::parse(f.defaultJson);
  return json();
}

// A starting value for an optional field the user switches on.
json firstValue(const SceneFieldInfo& f) {
  switch (f.type) {
    case Type::Bool:
      return false;
    case Type::String:
      return f.names.empty() ? json("") : json(f.names.front());
    case Type::Int:
      return f.oneOf.empty() ? json(f.hasLo ? static_cast<int>(f.lo) : 0) : json(f.oneOf.front());
    case Type::Number:
      return f.hasLo ? f.lo : 0.0;
    case Type::Vec3:
      return json::array({0.0, 0.0, 0.0});
    case Type::Vec4:
      return json::array({0.0, 0.0, 0.0, 1.0});
    case Type::Vec2List:
      return json::array();
  }
  return json();
}

void tooltip(const std::string& text) {
  if (!text.empty() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("%s", text.c_str());
}

// A combo over `options` (JSON values) with an "(unset)" entry for optional fields; options the
// device cannot do are disabled and say why.
bool comboWidget(json& doc, const SceneFieldInfo& f, const std::vector<json>& options,
                 const WhyNot& whyNot, std::string* currentReason) {
  const json cur = currentValue(doc, f);
  const bool optional = f.defaultJson.empty() && !f.required;
  auto label = [](const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  const std::string preview = cur.is_null() ? "(unset)" : label(cur);
  bool changed = false;
  if (!cur.is_null()) *currentReason = whyNot(f.path, cur);
  if (ImGui::BeginCombo(leafOf(f.path).c_str(), preview.c_str())) {
    if (optional && ImGui::Selectable("(unset)", cur.is_null())) {
      jsonErase(doc, f.path);
      changed = true;
    }
    for (const json& o : options) {
      const std::string why = whyNot(f.path, o);
      ImGui::BeginDisabled(!why.empty());
      if (ImGui::Selectable(label(o).c_str(), o == cur) && o != cur) {
        jsonSet(doc, f.path, o);
        changed = true;
      }
      ImGui::EndDisabled();
      tooltip(why.empty() ? f.doc : why);
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool fieldWidget(json& doc, const SceneFieldInfo& f, const WhyNot& whyNot) {
  ImGui::PushID(f.path.c_str());
  bool changed = false;
  std::string reason;  // why the current value cannot be rendered here
  const json cur = currentValue(doc, f);
  const bool optional = f.defaultJson.empty() && !f.required;
  const std::string leaf = leafOf(f.path);

  if (f.type == Type::String && !f.names.empty()) {
    std::vector<json> opts(f.names.begin(), f.names.end());
    changed = comboWidget(doc, f, opts, whyNot, &reason);
  } else if (f.type == Type::Int && !f.oneOf.empty()) {
    std::vector<json> opts(f.oneOf.begin(), f.oneOf.end());
    changed = comboWidget(doc, f, opts, whyNot, &reason);
  } else if (f.type == Type::Bool) {
    bool v = cur.is_boolean() && cur.get<bool>();
    const std::string whyOn = whyNot(f.path, json(true));
    ImGui::BeginDisabled(!v && !whyOn.empty());  // can always switch it off again
    if (ImGui::Checkbox(leaf.c_str(), &v)) {
      jsonSet(doc, f.path, v);
      changed = true;
    }
    ImGui::EndDisabled();
    tooltip(whyOn.empty() ? f.doc : whyOn);
    if (!whyOn.empty() && !v) reason = whyOn;
    if (v) reason = whyNot(f.path, json(true));
  } else {
    // Optional scalars and vectors: a checkbox switches between "unset" and a value.
    bool set = !cur.is_null();
    if (optional) {
      if (ImGui::Checkbox("##set", &set)) {
        if (set)
          jsonSet(doc, f.path, firstValue(f));
        else
          jsonErase(doc, f.path);
        changed = true;
      }
      tooltip("set / unset (unset: the default rule of docs/SCENE_FORMAT.md)");
      ImGui::SameLine();
    }
    const json v = currentValue(doc, f);
    if (v.is_null()) {
      ImGui::TextDisabled("%s (unset)", leaf.c_str());
      tooltip(f.doc);
    } else if (f.type == Type::Int) {
      int x = v.get<int>();
      const int lo = f.hasLo ? static_cast<int>(f.lo) : 0;
      const int hi = f.hasHi ? static_cast<int>(f.hi) : 0;
      if (ImGui::DragInt(leaf.c_str(), &x, 0.25f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp)) {
        jsonSet(doc, f.path, x);
        changed = true;
      }
      tooltip(f.doc);
      reason = whyNot(f.path, json(x));
    } else if (f.type == Type::Number) {
      float x = v.get<float>();
      // Open bounds are kept by the parser's check; the drag clamps to the closed range.
      const float lo = f.hasLo ? static_cast<float>(f.lo) : 0.0f;
      const float hi = f.hasHi ? static_cast<float>(f.hi) : 0.0f;
      const float speed = f.hasLo && f.hasHi ? static_cast<float>(f.hi - f.lo) / 500.0f : 0.01f;
      if (ImGui::DragFloat(leaf.c_str(), &x, speed, lo, hi, "%.4g",
                           f.hasLo || f.hasHi ? ImGuiSliderFlags_AlwaysClamp : 0)) {
        jsonSet(doc, f.path, x);
        changed = true;
      }
      tooltip(f.doc);
      reason = whyNot(f.path, json(x));
    } else if (f.type == Type::Vec3 || f.type == Type::Vec4) {
      const int n = f.type == Type::Vec3 ? 3 : 4;
      float x[4] = {0, 0, 0, 0};
      for (int i = 0; i < n; ++i) x[i] = v[static_cast<size_t>(i)].get<float>();
      const bool colour = leaf == "color" || f.path == "background";
      bool edited = false;
      if (colour)
        edited = n == 3 ? ImGui::ColorEdit3(leaf.c_str(), x, ImGuiColorEditFlags_Float)
                        : ImGui::ColorEdit4(leaf.c_str(), x, ImGuiColorEditFlags_Float);
      else
        edited = n == 3 ? ImGui::DragFloat3(leaf.c_str(), x, 0.01f)
                        : ImGui::DragFloat4(leaf.c_str(), x, 0.01f);
      if (edited) {
        json a = json::array();
        for (int i = 0; i < n; ++i) a.push_back(x[i]);
        jsonSet(doc, f.path, a);
        changed = true;
      }
      tooltip(f.doc);
      reason = whyNot(f.path, v);  // e.g. render.environment.sphere_up parallel to the direction
    } else {
      // Free text and lists: edited as JSON text, applied on Enter.
      std::string text = v.is_string() ? v.get<std::string>() : v.dump();
      char buf[512];
      std::snprintf(buf, sizeof buf, "%s", text.c_str());
      if (ImGui::InputText(leaf.c_str(), buf, sizeof buf, ImGuiInputTextFlags_EnterReturnsTrue)) {
        if (f.type == Type::String) {
          jsonSet(doc, f.path, std::string(buf));
          changed = true;
        } else {
          const json parsed = json::parse(buf, nullptr, false);
          if (!parsed.is_discarded()) {
            jsonSet(doc, f.path, parsed);
            changed = true;
          }
        }
      }
      tooltip(f.doc);
      reason = whyNot(f.path, v);  // e.g. render.environment.map: the file does not load
    }
  }
  if (!reason.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.3f, 1.0f), "  not here: %s", reason.c_str());
  }
  ImGui::PopID();
  return changed;
}

}  // namespace

const json* jsonAt(const json& doc, const std::string& path) {
  const json* cur = &doc;
  for (const std::string& p : splitPath(path)) {
    if (!cur->is_object()) return nullptr;
    const auto it = cur->find(p);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur;
}

void jsonSet(json& doc, const std::string& path, json value) {
  json* cur = &doc;
  const auto parts = splitPath(path);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    json& next = (*cur)[parts[i]];
    if (!next.is_object()) next = json::object();
    cur = &next;
  }
  (*cur)[parts.back()] = std::move(value);
}

void jsonErase(json& doc, const std::string& path) {
  json* cur = &doc;
  const auto parts = splitPath(path);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (!cur->is_object() || !cur->contains(parts[i])) return;
    cur = &(*cur)[parts[i]];
  }
  if (cur->is_object()) cur->erase(parts.back());
}

bool schemaWidgets(json& doc, const std::vector<SceneFieldInfo>& fields, const std::string& prefix,
                   const WhyNot& whyNot) {
  bool changed = false;
  std::string group;
  bool open = false;
  for (const SceneFieldInfo& f : fields) {
    if (f.path.rfind(prefix, 0) != 0) continue;
    const std::string g = parentOf(f.path);
    if (g != group || group.empty()) {
      if (open && !group.empty()) ImGui::TreePop();
      group = g;
      open = g.empty() ? true
                       : ImGui::TreeNodeEx(g.c_str(), g.rfind("render", 0) == 0
                                                          ? ImGuiTreeNodeFlags_DefaultOpen
                                                          : ImGuiTreeNodeFlags_None);
    }
    if (open) changed |= fieldWidget(doc, f, whyNot);
  }
  if (open && !group.empty()) ImGui::TreePop();
  return changed;
}

}  // namespace moire::viewer
