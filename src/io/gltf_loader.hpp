#pragma once
// glTF 2.0 (.gltf, .glb) -> moire::Scene. tinygltf stays inside gltf_loader.cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "io/scene_file.hpp"

namespace moire {

// Loads the glTF at `path` with every image decoded (OpenImageIO). Throws InputError naming the
// file and the field (JSON pointer-like, e.g. "meshes[0].primitives[1].attributes.POSITION") on a
// missing file, corrupt JSON/GLB, a URI outside the glTF's own folder, an image that fails to
// decode, or data that breaks the glTF spec.
// `overrides`: a scene file's materials block, applied to the materials it names (a block there
// replaces the glTF material's extras.moire.<block>); a name the glTF lacks is an error.
Scene loadGltf(const std::string& path, const MaterialOverrides& overrides = {});

// The scene file's glTF with its materials block: loadGltf(sf.gltfPath, sf.materials).
Scene loadSceneGltf(const SceneFile& sf);

// The same on bytes already in memory, as if read from `path` (its folder is where URIs resolve,
// its extension or the "glTF" magic decides GLB). For the fuzzer (tests/fuzz).
Scene parseGltf(const std::vector<uint8_t>& bytes, const std::string& path,
                const MaterialOverrides& overrides = {});

}  // namespace moire
