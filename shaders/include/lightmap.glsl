// Light maps (docs/techniques/light-maps.md, src/core/lightmap.hpp): precomputed
// lighting L in a linear float texture over TEXCOORD_0 or TEXCOORD_1, combined with the shading
// of docs/RENDERING.md "Shading". The CPU reference has its own version in src/ref/lightmap.cpp.
#ifndef MOIRE_LIGHTMAP_GLSL
#define MOIRE_LIGHTMAP_GLSL

#include "shared.h"

// R32G32B32A32_SFLOAT, one level, sampler LINEAR / CLAMP_TO_EDGE / maxLod 0 (src/gpu/lightmap_gpu).
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_LIGHTMAP) uniform sampler2D lightmapTex;

// True only in the pipelines of draws whose material has a light map: elsewhere the lookup is
// compiled out (llvmpipe runs both sides of a branch on a flat input; docs/PERFORMANCE.md).
layout(constant_id = 13) const bool kLightmap = false;

// The lit colour from base.rgb (core/lightmap.hpp LightmapMode): multiply base * L, ambient
// base * (ambient * L + lambert) when lit (else base), only L. `params`: DrawData::lightmap
// (x intensity); `lit`: light.enabled and not unlit; `lambert`: light.color * intensity *
// max(n.l, 0), the dynamic directional term.
vec3 lightmapApply(vec3 base, uint flags, vec4 params, vec2 uv, bool lit, float ambient,
                   vec3 lambert) {
  // Level 0 explicitly: no derivatives needed, and the image has one level anyway.
  const vec3 L = params.x * textureLod(lightmapTex, uv, 0.0).rgb;
  const uint mode = (flags >> MOIRE_LIGHTMAP_MODE_SHIFT) & 3u;
  if (mode == MOIRE_LIGHTMAP_ONLY) return L;
  if (mode == MOIRE_LIGHTMAP_AMBIENT) return lit ? base * (ambient * L + lambert) : base;
  return base * L;
}

#endif
