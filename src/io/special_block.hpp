#pragma once
// The material block `special` (docs/SCENE_FORMAT.md "Material block special"): glTF
// materials[i].extras.moire.special, or a scene file's materials.<name>.special, parsed into
// core SpecialMaps. One table drives validation, defaults and the generated docs table.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/special_maps.hpp"

namespace moire {

// Parses `block` (the block's JSON object). Errors are InputError(file, field + "." + name, ...):
// unknown fields, wrong types, out-of-range values and fields the mode does not use are refused.
SpecialMaps parseSpecialBlock(const nlohmann::json& block, const std::string& file,
                              const std::string& field);

// The markdown table of the block's fields (| Field | Type | Default | Allowed | Description |).
std::string specialBlockMarkdownTable();

}  // namespace moire
