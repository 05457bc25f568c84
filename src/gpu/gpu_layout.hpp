#pragma once
// The C++ view of shaders/include/shared.h, with the layout checks that keep it identical to what
// GLSL sees: FrameData is std140 (uniform block), DrawData std430 (storage block), both made only
// of 16-byte members (or four 4-byte scalars at the end), so std140/std430 and C++ agree.
#include <cstddef>

#include "core/scene.hpp"
#include "shared.h"

namespace moire::gpu {

using shared::DrawData;
using shared::FrameData;
using shared::PushConstants;

static_assert(sizeof(FrameData) ==
              64 + 4 * 16 + 2 * 16 + 64 + 4 * 16 + 11 * 16);  // + environment, + lighting
static_assert(offsetof(FrameData, iblParams) == 288);         // render.environment.lighting
static_assert(offsetof(FrameData, iblSh) == 320);
static_assert(offsetof(FrameData, envParams) == 224);
static_assert(offsetof(FrameData, envViewport) == 272);
static_assert(offsetof(FrameData, eye) == 128);
static_assert(offsetof(FrameData, invViewProj) == 160);
static_assert(offsetof(FrameData, aaOffset) == 112);
static_assert(offsetof(FrameData, lightDirection) == 64);
static_assert(offsetof(FrameData, lightAmbient) == 96);
static_assert(sizeof(DrawData) == 3 * 64 + 16 + 16 + 2 * 16 + 16 + 64 + 2 * 16 + 16 + 5 * 16 +
                                      2 * (3 * 16 + 64) + 2 * 16 + 64 + 5 * 16 + 2 * 16 + 3 * 16 +
                                      64);           // + normal mapping
static_assert(offsetof(DrawData, emissive) == 464);  // emissive materials
static_assert(offsetof(DrawData, emissiveUv) == 512);
static_assert(offsetof(DrawData, pbr) == 576);  // render.shading = pbr
static_assert(offsetof(DrawData, pbrUv) == 624);
static_assert(offsetof(DrawData, occlusionUv) == 720);
static_assert(offsetof(DrawData, procedural) == 784);  // procedural textures
static_assert(offsetof(DrawData, relief) == 864);      // relief mapping
static_assert(offsetof(DrawData, normalMap) == 896);   // normal mapping
static_assert(offsetof(DrawData, normalUv) == 944);
static_assert(offsetof(DrawData, lightmap) == 256);   // light maps
static_assert(offsetof(DrawData, mapMatrix) == 272);  // projection mappings
static_assert(offsetof(DrawData, mapMode) == 336);
static_assert(offsetof(DrawData, mapParams) == 352);
static_assert(offsetof(DrawData, envReflect) == 368);  // environment mapping
static_assert(offsetof(DrawData, special) == 384);     // special texture maps
static_assert(offsetof(DrawData, specialBoxMax) == 448);
static_assert(offsetof(DrawData, texMode) == 224);
static_assert(offsetof(DrawData, texLod) == 240);
static_assert(offsetof(DrawData, normalMatrix) == 64);
static_assert(offsetof(DrawData, uvTransform) == 128);
static_assert(offsetof(DrawData, baseColorFactor) == 192);
static_assert(offsetof(DrawData, texCoord) == 208);
static_assert(offsetof(DrawData, flags) == 220);
// std430 array stride of DrawData is its size rounded to 16 (its base alignment).
static_assert(sizeof(DrawData) % 16 == 0);
static_assert(sizeof(PushConstants) == 4);
// Push constants must fit the guaranteed minimum (maxPushConstantsSize >= 128, spec table
// "Required Limits").
static_assert(sizeof(PushConstants) <= 128);

// moire::Vertex as the vertex input reads it (docs: position@0, normal@12, uv0@24, uv1@32,
// color@40, tangent@56, stride 72).
static_assert(offsetof(Vertex, position) == 0);
static_assert(offsetof(Vertex, normal) == 12);
static_assert(offsetof(Vertex, uv0) == 24);
static_assert(offsetof(Vertex, uv1) == 32);
static_assert(offsetof(Vertex, color) == 40);
static_assert(offsetof(Vertex, tangent) == 56);
static_assert(sizeof(Vertex) == 72);

static_assert(static_cast<unsigned>(AlphaMode::Opaque) == MOIRE_ALPHA_OPAQUE);
static_assert(static_cast<unsigned>(AlphaMode::Mask) == MOIRE_ALPHA_MASK);
static_assert(static_cast<unsigned>(AlphaMode::Blend) == MOIRE_ALPHA_BLEND);

}  // namespace moire::gpu
