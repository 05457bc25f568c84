#pragma once
// A material's `emissive` block (docs/techniques/pbr-materials.md): the scene file's
// materials.<name>.emissive (or a glTF's extras.moire.emissive), which changes the glTF's own
// emission without editing the model:
//   {"factor": [r, g, b] in [0, 1] (linear), "strength": >= 0}
// Each field given replaces the material's emissiveFactor / KHR_materials_emissive_strength; an
// absent field keeps the glTF's value. The emissive texture stays the glTF's.
#include <optional>
#include <string>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

namespace moire {

struct EmissiveBlock {
  std::optional<glm::vec3> factor;
  std::optional<float> strength;
};

// Throws InputError(file, field + ".<key>", ...) for a block that is not an object, an unknown
// key, or a value out of range.
EmissiveBlock parseEmissiveBlock(const nlohmann::json& block, const std::string& file,
                                 const std::string& field);

}  // namespace moire
