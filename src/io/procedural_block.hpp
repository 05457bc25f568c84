#pragma once
// The material block `procedural` (docs/SCENE_FORMAT.md "Material block procedural"): glTF
// materials[i].extras.moire.procedural, or a scene file's materials.<name>.procedural, parsed
// into core ProceduralTexture. One table drives validation, defaults and the generated docs table.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/procedural_texture.hpp"

namespace moire {

// Parses `block` (the block's JSON object). Errors are InputError(file, field + "." + name, ...):
// unknown fields, wrong types, out-of-range values and fields the pattern does not use.
ProceduralTexture parseProceduralBlock(const nlohmann::json& block, const std::string& file,
                                       const std::string& field);

// The markdown table of the block's fields (| Field | Type | Default | Allowed | Used by | ...).
std::string proceduralBlockMarkdownTable();

}  // namespace moire
