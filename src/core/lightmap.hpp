#pragma once
// Light maps (docs/techniques/light-maps.md): a material's precomputed lighting, a linear RGB
// texture over one of its UV sets, baked by `moire bake lightmap` (src/ref/lightmap_bake) and
// applied by both renderers (shaders/include/lightmap.glsl, src/ref/lightmap.cpp). The scene file
// or the glTF material sets it as the `lightmap` block of the material's moire extras
// (docs/SCENE_FORMAT.md).
#include <memory>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "core/image.hpp"

namespace moire {

// How the light-map value L (rgb, times `intensity`) enters the shading of
// docs/RENDERING.md "Shading" (base = baseColorFactor * texture * vertex colour):
//   multiply: base.rgb *= L. L replaces the whole dynamic lighting term (ambient + Lambert);
//             light.enabled and KHR_materials_unlit do not apply (the light map is the lighting).
//   ambient:  base.rgb *= light.ambient * L + Lambert: L scales only the constant ambient term
//             (an ambient-occlusion map); the directional light stays dynamic. Without lighting
//             (light.enabled false or an unlit material) base is unchanged, as without a map.
//   only:     base.rgb = L: the light map alone on a white surface (for looking at a bake).
enum class LightmapMode { Multiply = 0, Ambient = 1, Only = 2 };

// The mode's name (core/enum_names.hpp holds the list).
const char* toString(LightmapMode m);

struct LightmapSettings {
  bool enabled = false;  // the material has a lightmap block
  std::string image;     // as written in the block
  std::string path;      // resolved against the glTF's folder
  int texcoord = 1;      // 0: TEXCOORD_0, 1: TEXCOORD_1 (default 1 when the mesh has it)
  LightmapMode mode = LightmapMode::Multiply;
  float intensity = 1.0f;  // multiplies L
  // Linear float RGBA, row 0 at the top (texel (0,0) at uv (0,0), Vulkan's convention). Null when
  // the image could not be read: then `loadError` says why and a renderer that draws with the
  // material throws it (the bake command, which writes the image, does not need it).
  std::shared_ptr<const ImageF> texels;
  std::string errorFile, errorField, errorMessage;

  // Throws the stored read error when the image is missing. Both renderers call it for every
  // material they draw with a light map.
  const ImageF& require() const {
    if (!texels) throw InputError(errorFile, errorField, errorMessage);
    return *texels;
  }
};

}  // namespace moire
