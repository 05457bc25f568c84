#pragma once
// The material block `lightmap` (docs/SCENE_FORMAT.md "Light maps"; docs/techniques/light-maps.md):
//   {"image": "floor_ao.exr", "texcoord": 0 | 1, "mode": "multiply" | "ambient" | "only",
//    "intensity": 1, "enabled": true}
// read from glTF extras.moire.lightmap or a scene file's materials.<name>.lightmap. The glTF
// loader resolves `image` against the file the block came from and reads it (lightmapOf).
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/lightmap.hpp"

namespace moire {

struct LightmapBlock {
  bool enabled = true;
  std::string image;            // as written; required when enabled
  std::optional<int> texcoord;  // absent: 1 when a primitive using the material has TEXCOORD_1
  LightmapMode mode = LightmapMode::Multiply;
  float intensity = 1.0f;
};

// Errors are InputError(file, field + ".<key>", ...) in the schema's wording (io/field_schema.hpp).
LightmapBlock parseLightmapBlock(const nlohmann::json& block, const std::string& file,
                                 const std::string& field);

}  // namespace moire
