#version 460
// Transform (docs/RENDERING.md, "Transform"): clip = proj * view * world * position; the world
// normal is normalize(normalMatrix * normal). The projection already flips y and maps depth to
// [0, 1], so nothing here adjusts for Vulkan's conventions.
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"
#define MOIRE_SPECIAL_VERTEX_ONLY 1
#include "special_maps.glsl"

layout(location = MOIRE_LOC_POSITION) in vec3 inPosition;
layout(location = MOIRE_LOC_NORMAL) in vec3 inNormal;
layout(location = MOIRE_LOC_UV0) in vec2 inUv0;
layout(location = MOIRE_LOC_UV1) in vec2 inUv1;
layout(location = MOIRE_LOC_COLOR) in vec4 inColor;
layout(location = MOIRE_LOC_TANGENT) in vec4 inTangent;

// No `centroid`: with sample shading off the fragment is shaded once at the pixel centre
// (docs/RENDERING.md, MSAA), which is where non-centroid inputs are interpolated;
// render.aa.centroid moves that point with interpolateAtCentroid in mesh.frag.
layout(location = 0) out vec3 vNormal;
// The base colour texture coordinate, already selected (TEXCOORD_n) and transformed
// (KHR_texture_transform). The transform is affine, so transforming here and interpolating equals
// interpolating and transforming (docs/RENDERING.md). It must not be done in the fragment shader
// from the storage buffer: lavapipe masks storage-buffer loads in helper invocations (they read
// 0), which breaks the 2x2-quad derivatives, and so the LOD, on every quad a triangle edge crosses.
layout(location = 1) out vec2 vUv;
layout(location = 2) out vec4 vColor;
// render.texture: the same coordinate interpolated in screen space (interpolation = affine), and
// the per-draw texture state as flat inputs, which helper invocations receive like every lane
// (a storage-buffer load in the fragment shader would read 0 there on lavapipe, see vUv).
layout(location = 3) noperspective out vec2 vUvAffine;
layout(location = 4) flat out uvec4 vTexMode;  // x, y: DrawData::texMode; z: flags; w: alphaMode
layout(location = 5) flat out vec4 vTexLod;
// The draw's material constants for every fragment: flat inputs, set up once per triangle, where
// a storage-buffer load of DrawData in the fragment shader cost every fragment (a 464-byte
// struct: 15 ms of a 1080p frame of the default scene on lavapipe, docs/PERFORMANCE.md).
layout(location = 13) flat out vec4 vBaseColorFactor;
// For the features that shade from positions rather than from the texture coordinate
// (reflection, projection mappings, 3D textures, light maps): the world-space position, the
// object-space position and normal (before DrawItem::world) and the raw TEXCOORD_1.
layout(location = 6) out vec3 vWorldPos;
layout(location = 7) out vec3 vObjPos;
layout(location = 8) out vec3 vObjNormal;
layout(location = 9) out vec2 vUv1;
// Light maps on TEXCOORD_0: the raw coordinate (vUv is the base colour's, transformed).
layout(location = 10) out vec2 vUv0;
// Projection mappings (shaders/include/mapping.glsl): the proxy-space position
// (mapMatrix is affine, or the projector's projection: interpolating its result equals
// transforming the interpolated position, and the projective divide happens per fragment), and
// as flat values the mapping type and render.debug (x: type | view << 8), the repeat (y, z as
// float bits) and the triangle's heat-map value (w, float bits).
layout(location = 14) out vec4 vMapCoord;
layout(location = 15) flat out uvec4 vMapFlat;

// render.debug: one value per triangle (core distortionField). The renderer draws de-indexed
// copies of the primitives then, so the triangle is (gl_VertexIndex - first vertex) / 3 and every
// vertex of it, the provoking one included, carries its value.
layout(std430, set = MOIRE_SET_FRAME,
       binding = MOIRE_BINDING_DISTORTION_SSBO) readonly buffer DistortionSsbo {
  float distortion[];
};
// Special texture maps (special_maps.glsl): x the per-vertex 1D coordinate (contour
// lines, post-classification's scalar), yzw the wood volume's coordinate; the mode (and whether
// the material is double-sided) as a flat input, which helper invocations receive too.
layout(location = 11) out vec4 vSpecial;
layout(location = 12) flat out uvec4 vSpecialMode;
// Emissive materials (emissive.glsl): the emissive texture's coordinate (its own texCoord and
// KHR_texture_transform), the emission and the texture's modes, as flat inputs for the same
// reason as vTexMode.
layout(location = 16) out vec2 vEmissiveUv;
layout(location = 17) flat out vec4 vEmissive;
layout(location = 18) flat out uvec4 vEmissiveMode;
layout(location = 19) flat out vec4 vEmissiveLod;
// render.shading = pbr (pbr.glsl): the metallic-roughness texture's coordinate, the factors and
// the texture's modes, likewise.
layout(location = 20) out vec2 vPbrUv;
layout(location = 21) flat out vec4 vPbr;
layout(location = 22) flat out uvec4 vPbrMode;
layout(location = 23) flat out vec4 vPbrLod;
// The occlusion texture's coordinate and modes (its strength is vPbr.z).
layout(location = 24) out vec2 vOcclusionUv;
layout(location = 25) flat out uvec4 vOcclusionMode;
layout(location = 26) flat out vec4 vOcclusionLod;
// Relief mapping (relief.glsl): the world-space tangent (mat3(world) * tangent: a direction in
// the surface) with w the bitangent's sign, negated for a mirroring world matrix (there
// cross(M n, M t) = -M cross(n, t)); and the march's parameters as a flat input, which helper
// invocations receive too (the marched coordinate's quad derivatives need them).
layout(location = 27) out vec4 vTangent;
layout(location = 28) flat out uvec4 vRelief;
// Normal mapping (normal_map.glsl): the normal texture's coordinate, its modes with x the scale
// (float bits: the fragment shader needs no texCoord) and its LOD state, as vOcclusion*. These
// take the last of lavapipe's 32 locations.
layout(location = 29) out vec2 vNormalUv;
layout(location = 30) flat out uvec4 vNormalMode;
layout(location = 31) flat out vec4 vNormalLod;
// Pre-classification looks the transfer function up per vertex.
layout(set = MOIRE_SET_MATERIAL, binding = MOIRE_BINDING_TEX1D) uniform sampler1D specialTex1D;

void main() {
  DrawData d = draws[pc.drawIndex];
  const vec4 world = d.world * vec4(inPosition, 1.0);
  gl_Position = frame.viewProj * world;
  vWorldPos = world.xyz;
  vObjPos = inPosition;
  vObjNormal = inNormal;
  vUv1 = inUv1;
  vUv0 = inUv0;
  vNormal = normalize(mat3(d.normalMatrix) * inNormal);
  const vec2 uvN = d.texCoord == 1u ? inUv1 : inUv0;
  vUv = (mat3(d.uvTransform) * vec3(uvN, 1.0)).xy;
  vColor = inColor;
  vUvAffine = vUv;
  vTexMode = uvec4(d.texMode.xy, d.flags, d.alphaMode);
  vBaseColorFactor = d.baseColorFactor;
  vTexLod = d.texLod;
  vMapCoord = d.mapMatrix * vec4(inPosition, 1.0);
  vEmissiveUv = (mat3(d.emissiveUv) * vec3(d.emissiveMode.x == 1u ? inUv1 : inUv0, 1.0)).xy;
  vEmissive = d.emissive;
  vEmissiveMode = d.emissiveMode;
  vEmissiveLod = d.emissiveLod;
  vPbrUv = (mat3(d.pbrUv) * vec3(d.pbrMode.x == 1u ? inUv1 : inUv0, 1.0)).xy;
  vPbr = d.pbr;
  vPbrMode = d.pbrMode;
  vPbrLod = d.pbrLod;
  vOcclusionUv =
      (mat3(d.occlusionUv) * vec3(d.occlusionMode.x == 1u ? inUv1 : inUv0, 1.0)).xy;
  vOcclusionMode = d.occlusionMode;
  vOcclusionLod = d.occlusionLod;
  const float mirror = determinant(mat3(d.world)) < 0.0 ? -1.0 : 1.0;
  vTangent = vec4(mat3(d.world) * inTangent.xyz, inTangent.w * mirror);
  vRelief = d.relief;
  vNormalUv = (mat3(d.normalUv) * vec3(d.normalMode.x == 1u ? inUv1 : inUv0, 1.0)).xy;
  vNormalMode = uvec4(floatBitsToUint(d.normalMap.x), d.normalMode.yzw);
  vNormalLod = d.normalLod;
  float heat = 0.0;
  if (d.mapMode.y != 0u)
    heat = distortion[d.mapMode.z + uint(gl_VertexIndex - int(d.mapMode.w)) / 3u];
  vMapFlat = uvec4(d.mapMode.x | d.mapMode.y << 8, floatBitsToUint(d.mapParams.x),
                   floatBitsToUint(d.mapParams.y), floatBitsToUint(heat));
  vSpecial = vec4(0.0);
  // z: the material's alphaCutoff (MASK), as bits, beside the special-map mode.
  vSpecialMode = uvec4(d.special.x, (d.flags & MOIRE_FLAG_DOUBLE_SIDED) != 0u ? 1u : 0u,
                       floatBitsToUint(d.alphaCutoff), 0u);
  if (d.special.x != MOIRE_SPECIAL_NONE) {
    const uint m = d.special.x;
    const float t = smVertexCoord(d, inPosition, world.xyz, inUv1);
    if (m == MOIRE_SPECIAL_CONTOUR || m == MOIRE_SPECIAL_POST_CLASS) vSpecial.x = t;
    // Pre-classification: the colour per vertex (level 0: a vertex has no derivatives), then
    // interpolated like any vertex colour.
    if (m == MOIRE_SPECIAL_PRE_CLASS) vColor *= textureLod(specialTex1D, t, 0.0);
    if (m == MOIRE_SPECIAL_WOOD)
      vSpecial.yzw =
          (inPosition - d.specialBoxMin.xyz) / (d.specialBoxMax.xyz - d.specialBoxMin.xyz);
  }
}
