#pragma once
// The material block `mapping` (docs/SCENE_FORMAT.md "Material blocks: mapping"): read
// from a material's merged moire extras (glTF `extras.moire.mapping`, or a scene file's
// `materials.<name>.mapping`, which replaces it).
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/mapping.hpp"

namespace moire {

// `block` is the value of the `mapping` key; errors are InputError(file, field + ".<key>", ...).
MappingSettings parseMappingBlock(const nlohmann::json& block, const std::string& file,
                                  const std::string& field);

}  // namespace moire
