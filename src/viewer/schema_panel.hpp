#pragma once
// The settings panel, generated from the scene-file schema (io/scene_file's table via
// sceneFieldSchema()): one Dear ImGui widget per field, editing the scene document as JSON. A new
// schema entry appears here with no viewer change. The document is re-parsed by the scene-file
// parser after each edit, so the panel can never produce settings the file could not hold.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/scene_file.hpp"

namespace moire::viewer {

// The value at a dotted path ("render.aa.samples"), or nullptr.
const nlohmann::json* jsonAt(const nlohmann::json& doc, const std::string& path);
void jsonSet(nlohmann::json& doc, const std::string& path, nlohmann::json value);
void jsonErase(nlohmann::json& doc, const std::string& path);

// Why `path` may not take `value` on this device ("" when it may): the viewer answers by parsing
// the document with the value and asking the renderer (GpuRenderer::checkSupported).
using WhyNot = std::function<std::string(const std::string& path, const nlohmann::json& value)>;

// Widgets for every field whose path starts with `prefix`, grouped by their parent path.
// Options the device cannot do are drawn disabled with the reason as tooltip and in the text
// after the widget. Returns true when `doc` changed.
bool schemaWidgets(nlohmann::json& doc, const std::vector<SceneFieldInfo>& fields,
                   const std::string& prefix, const WhyNot& whyNot);

}  // namespace moire::viewer
