#pragma once
// The material block `relief` (docs/SCENE_FORMAT.md "Material block relief"): glTF
// materials[i].extras.moire.relief, or a scene file's materials.<name>.relief, parsed into core
// ReliefMapping. One table drives validation, defaults and the generated docs table. The height
// texture's existence is checked by the glTF loader, which knows the textures.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/relief_mapping.hpp"

namespace moire {

// Parses `block` (the block's JSON object). Errors are InputError(file, field + "." + name, ...):
// unknown fields, wrong types, out-of-range values, a missing height_texture and fields the
// method does not use.
ReliefMapping parseReliefBlock(const nlohmann::json& block, const std::string& file,
                               const std::string& field);

// The markdown table of the block's fields.
std::string reliefBlockMarkdownTable();

}  // namespace moire
