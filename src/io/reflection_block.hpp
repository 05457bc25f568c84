#pragma once
// A material's `reflection` block (docs/techniques/environment-maps.md): glTF material
// extras.moire.reflection, or the scene file's materials.<name>.reflection, which replaces it (the
// loader merges the two and hands the result to convertMaterial).
//   {"factor": 0..1 (default 1), "roughness": 0..1 (default 0)}
// factor mixes the shaded base colour with the mirror reflection of render.environment;
// roughness selects a blurrier mip level (core/environment.hpp reflectionLod).
#include <string>

#include <nlohmann/json.hpp>

#include "core/environment.hpp"

namespace moire {

// `block`: the material's effective reflection block (the loader's merge of extras.moire and the
// scene file). `field`: the block's name for messages (e.g.
// "materials[2].extras.moire.reflection" or "materials.mirror.reflection"). Throws
// InputError(file, field + ".<key>", ...) for a block that is not an object, an unknown key, or a
// value that is not a number in [0, 1].
ReflectionMaterial parseReflectionBlock(const nlohmann::json& block, const std::string& file,
                                        const std::string& field);

}  // namespace moire
