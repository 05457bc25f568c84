#pragma once
// The scene file (JSON; every field in docs/SCENE_FORMAT.md): the glTF it renders plus
// RenderSettings. `--set key=value` overrides go through the same validation as the file.
#include <string>
#include <vector>

#include "core/settings.hpp"

namespace moire {

// The scene file's `materials` block (docs/SCENE_FORMAT.md "Per-material settings"): for a
// material name, or "*" for every material, moire extension blocks ("texture", ...) that replace
// the glTF material's `extras.moire.<block>`. Kept as JSON here; the glTF loader applies it, since
// only there are the material names known.
struct MaterialOverrides {
  std::string file;  // the scene file, for messages
  std::string json;  // the "materials" object as JSON text; "" when the scene file has none
};

// The moire extension blocks a material may carry (glTF extras.moire.<block> or the scene file's
// materials.<name>.<block>); any other key is an error naming it.
const std::vector<std::string>& materialBlockNames();

struct SceneFile {
  std::string path;      // the scene file ("" when rendering a glTF directly)
  std::string gltfPath;  // resolved: relative paths are relative to the scene file's folder
  RenderSettings settings;
  MaterialOverrides materials;
};

// `overrides` are "dotted.path=value" strings; value is parsed as JSON (a number, true/false,
// [1,2,3], "text") and falls back to a plain string. Throws InputError naming the file and field
// for unknown fields, wrong types, out-of-range values and malformed overrides.
SceneFile loadSceneFile(const std::string& path, const std::vector<std::string>& overrides = {});

// A glTF given directly: default settings plus the overrides.
SceneFile sceneFileForGltf(const std::string& gltfPath,
                           const std::vector<std::string>& overrides = {});

// Either of the two, decided by the extension (.json vs .gltf/.glb).
SceneFile loadSceneOrGltf(const std::string& path, const std::vector<std::string>& overrides = {});

// Parses scene-file JSON held in memory, as loadSceneFile does for a file. `path` names the scene
// file in messages and is the folder a relative "gltf" is resolved against.
SceneFile parseSceneFile(const std::string& jsonText, const std::string& path,
                         const std::vector<std::string>& overrides = {});

// Every scene-file field as a Markdown table (field, type, default, allowed values, description),
// generated from the parser's schema. docs/SCENE_FORMAT.md contains exactly this table.
std::string sceneFormatMarkdownTable();

// The dotted paths of every scene-file field, in schema order (for `--set` help and completion).
std::vector<std::string> sceneFieldPaths();

// One scene-file field as the schema table describes it, for code that builds UI from the schema
// (the viewer's panel): a new schema entry shows up there without further code.
struct SceneFieldInfo {
  enum class Type { Int, Number, Bool, String, Vec3, Vec4, Vec2List };
  std::string path;
  Type type = Type::Int;
  std::string defaultJson;  // the default as JSON text; "" when the field has none
  bool required = false;
  bool hasLo = false, hasHi = false, loOpen = false, hiOpen = false;
  double lo = 0.0, hi = 0.0;       // numbers, and each component of vectors
  std::vector<int> oneOf;          // integers: allowed values (empty: any in range)
  std::vector<std::string> names;  // strings: allowed values (empty: any text)
  std::string doc;
};
// Every field, in schema order.
std::vector<SceneFieldInfo> sceneFieldSchema();

// A material's texture overrides (glTF material "extras": {"moire": {"texture": {...}}}): the
// JSON object, checked against the render.texture fields of the schema; errors name `field`
// (e.g. "materials[2].extras.moire.texture") instead of render.texture.
TextureSettings parseTextureOverrides(const std::string& jsonText, const std::string& file,
                                      const std::string& field);

}  // namespace moire
