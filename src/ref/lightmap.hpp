#pragma once
// Light maps on the CPU reference (docs/techniques/light-maps.md): the lookup and how it combines
// with the shading (core/lightmap.hpp). Written independently of shaders/include/lightmap.glsl.
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/image.hpp"
#include "core/lightmap.hpp"

namespace moire::ref {

// Bilinear lookup at level 0 with CLAMP_TO_EDGE in u and v (Vulkan spec, "Texel Filtering" and
// "Wrapping Operation"): u' = u * W - 1/2, i0 = floor(u'), alpha = frac(u'), texels i0 and i0 + 1
// clamped to [0, W - 1], likewise v; weights unquantized (the float path of a float format).
glm::vec3 sampleLightmap(const ImageF& map, glm::vec2 uv);

// The lighting factor k with base.rgb * k the lit colour (core/lightmap.hpp LightmapMode), given
// L (the lookup times intensity), the renderer's ambient and Lambert terms and whether the
// fragment is lit at all. For LightmapMode::Only the caller replaces base.rgb by k.
glm::vec3 lightmapFactor(LightmapMode mode, glm::vec3 L, bool lit, float ambient,
                         glm::vec3 lambert);

}  // namespace moire::ref
