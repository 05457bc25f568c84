// Bindings, push constants and per-draw / per-frame data shared by the C++ side (src/gpu) and the
// GLSL shaders, so that the two can never disagree on a layout (niagara's config.h pattern).
// C++ checks the sizes and offsets with static_asserts in src/gpu/gpu_layout.hpp.
#ifndef MOIRE_SHARED_H
#define MOIRE_SHARED_H

#ifdef __cplusplus
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace moire::gpu::shared {
using uint = uint32_t;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
#endif

// Descriptor set 0: per frame. Set 1: the base colour texture of the current draw.
#define MOIRE_SET_FRAME 0
#define MOIRE_BINDING_FRAME_UBO 0
#define MOIRE_BINDING_DRAW_SSBO 1
#define MOIRE_SET_MATERIAL 1
#define MOIRE_BINDING_BASE_COLOR 0
#define MOIRE_BINDING_LIGHTMAP 3  // light maps: the material's light map
// Environment mapping: the environment of the draw as a cube view (a cube map, or a
// 1x1 placeholder) and every map as a 2D array of its images (the manual cube lookup reads a
// cube's faces here); shaders/include/reflection.glsl.
#define MOIRE_BINDING_ENV 4
#define MOIRE_BINDING_ENV_FLAT 5
// Special texture maps: the 1D texture (sampler1D) and the 3D volume (sampler3D) of the
// material block `special`; one-texel dummies for draws without.
#define MOIRE_BINDING_TEX1D 1
#define MOIRE_BINDING_TEX3D 2
// Emissive materials: the emissive texture of the draw (the white texture where none).
#define MOIRE_BINDING_EMISSIVE 6
// render.shading = pbr: the metallic-roughness texture (UNORM; the white texture where none).
#define MOIRE_BINDING_METAL_ROUGH 7
// render.shading = pbr: the occlusion texture (UNORM; the white texture where none).
#define MOIRE_BINDING_OCCLUSION 8
// Relief mapping: the height map (UNORM, red; the white texture where none).
#define MOIRE_BINDING_HEIGHT 9
// Normal mapping: the material's normalTexture (UNORM RGB; the white texture where none).
#define MOIRE_BINDING_NORMAL 10

// Vertex input locations (moire::Vertex, 72 bytes).
#define MOIRE_LOC_POSITION 0
#define MOIRE_LOC_NORMAL 1
#define MOIRE_LOC_UV0 2
#define MOIRE_LOC_UV1 3
#define MOIRE_LOC_COLOR 4
#define MOIRE_LOC_TANGENT 5  // xyz tangent, w bitangent sign (core/tangents.hpp)

// DrawData::alphaMode values (moire::AlphaMode order).
#define MOIRE_ALPHA_OPAQUE 0u
#define MOIRE_ALPHA_MASK 1u
#define MOIRE_ALPHA_BLEND 2u

// DrawData::texMode.x bits (render.texture, resolved per material by core resolveTexture).
#define MOIRE_TEX_AFFINE 1u        // interpolation = affine (noperspective texture coordinate)
#define MOIRE_TEX_SHADER 2u        // filter_impl = shader: filters.glsl instead of the sampler
#define MOIRE_TEX_FILTER_SHIFT 4u  // 4 bits: moire::TextureFilter
#define MOIRE_TEX_DEBUG_SHIFT 8u   // 4 bits: moire::TextureDebug
// DrawData::texMode.y: wrapU (bits 0-3), wrapV (4-7), border colour (8-11) as moire's enums.

// DrawData::flags bits.
#define MOIRE_FLAG_UNLIT 1u
#define MOIRE_FLAG_DOUBLE_SIDED 2u
#define MOIRE_FLAG_ALPHA_TO_COVERAGE 4u  // MASK drawn with alphaToCoverageEnable: no discard
// Light maps, bits 24-27: the draw's material has one; its mode (moire::LightmapMode)
// in bits 25-26; texcoord 1 in bit 27 (else TEXCOORD_0).
#define MOIRE_FLAG_LIGHTMAP (1u << 24)
#define MOIRE_LIGHTMAP_MODE_SHIFT 25u
#define MOIRE_LIGHTMAP_MULTIPLY 0u
#define MOIRE_LIGHTMAP_AMBIENT 1u
#define MOIRE_LIGHTMAP_ONLY 2u
#define MOIRE_FLAG_LIGHTMAP_UV1 (1u << 27)

// Projection mappings: DrawData::mapMode.x, moire::MappingType order.
#define MOIRE_MAP_UV 0u
#define MOIRE_MAP_PLANAR 1u
#define MOIRE_MAP_CYLINDER 2u
#define MOIRE_MAP_SPHERE 3u
#define MOIRE_MAP_CUBE 4u
#define MOIRE_MAP_PROJECTIVE 5u
// The distortion heat map (render.debug): per-triangle values (core distortionField), one float
// each, read by mesh.vert (set 0, vertex stage only: never in the fragment shader, see vUv).
#define MOIRE_BINDING_DISTORTION_SSBO 2
// render.environment.lighting (docs/techniques/image-based-lighting.md): the baked maps, in set 0
// (one per frame, not per material): the irradiance cube, the specular chain, the split-sum table.
#define MOIRE_BINDING_IBL_IRRADIANCE 12
#define MOIRE_BINDING_IBL_SPECULAR 13
#define MOIRE_BINDING_IBL_LUT 14
// Environment mapping (bits 8..15): the material reflects render.environment.
#define MOIRE_FLAG_REFLECTIVE (1u << 8)
// Emissive materials (bit 9): the draw adds DrawData::emissive (its pipeline has mesh.frag's
// constant_id 17 on).
#define MOIRE_FLAG_EMISSIVE (1u << 9)
// render.shading = pbr (bit 10): the draw is shaded by pbr.glsl (constant_id 18).
#define MOIRE_FLAG_PBR (1u << 10)
// Special texture maps, bits 20..23: the draw has a `special` block (its pipeline has
// mesh.frag's constant_id 12 on).
#define MOIRE_FLAG_SPECIAL (1u << 20)

// DrawData::special.x: moire::SpecialMode (core/special_maps.hpp), in its order.
#define MOIRE_SPECIAL_NONE 0u
#define MOIRE_SPECIAL_ISOPHOTE 1u
#define MOIRE_SPECIAL_TOON 2u
#define MOIRE_SPECIAL_CONTOUR 3u
#define MOIRE_SPECIAL_WOOD 4u
#define MOIRE_SPECIAL_PRE_CLASS 5u
#define MOIRE_SPECIAL_POST_CLASS 6u

// DrawData::procedural.x: moire::ProceduralPattern (core/procedural_texture.hpp), in its order.
#define MOIRE_PROC_NONE 0u
#define MOIRE_PROC_CHECKER 1u
#define MOIRE_PROC_STRIPES 2u
#define MOIRE_PROC_NOISE 3u

// Uniform buffer (std140). Every member is a vec4 or mat4 so std140 and C++ agree without padding.
struct FrameData {
  mat4 viewProj;        // proj * view (resolveView)
  vec4 lightDirection;  // xyz: direction the light travels (world); w: 1 when the light is enabled
  vec4 lightColor;      // rgb: light.color; a: light.intensity
  vec4 lightAmbient;    // x: light.ambient
  // render.aa emulated sample locations (docs/RENDERING.md "Emulated sample locations"): xy is
  // the offset from this pass's sample back to the pixel centre, in pixels (interpolateAtOffset);
  // z is 1 when inputs are interpolated there (MSAA semantics), 0 otherwise (every other render).
  // w is 1 for render.aa.centroid: inputs are interpolated at the centroid (interpolateAtCentroid).
  vec4 aaOffset;
  // The camera, for view-dependent shading (reflection, background): eye.xyz is the camera
  // position in world space and eye.w 1 for a perspective camera; for an orthographic one (w 0)
  // every view ray runs along viewForward.xyz. invViewProj maps clip space back to world space
  // (without the emulated sample-location offset above), for per-pixel view rays.
  vec4 eye;
  vec4 viewForward;
  mat4 invViewProj;
  // Environment mapping (reflection.glsl): x the map type (MOIRE_ENV_*), y
  // render.environment.intensity, z 1 for the manual cube-face lookup, w the map's mip levels.
  vec4 envParams;
  vec4 envSphereToViewer;  // sphere maps: the frame (xyz), render.environment.sphere_direction
  vec4 envSphereUp;        // and sphere_up
  vec4 envViewport;        // xy: the framebuffer size in pixels (the background's view rays),
                           // zw: the band's first pixel in the frame (gpu_renderer.cpp bands)
  // render.environment.lighting (ibl.glsl): x 1 when on, y its intensity, z the specular chain's
  // levels - 1, w 1 for the SH irradiance (0: the cube); iblRotation.xy = cos, sin of the
  // rotation about +y; iblSh the radiance's 9 SH coefficients (rgb).
  vec4 iblParams;
  vec4 iblRotation;
  vec4 iblSh[9];
};

// One element per draw of the storage buffer (std430), indexed by PushConstants::drawIndex.
struct DrawData {
  mat4 world;         // DrawItem::world
  mat4 normalMatrix;  // DrawItem::normalMatrix in the upper 3x3
  mat4 uvTransform;   // TextureTransform::matrix() in the upper 3x3: uv' = (M * vec3(uv, 1)).xy
  vec4 baseColorFactor;
  uint texCoord;  // 0: TEXCOORD_0, 1: TEXCOORD_1
  uint alphaMode;
  float alphaCutoff;
  uint flags;
  uvec4 texMode;  // x: MOIRE_TEX_* bits; y: address modes and border colour
  vec4 texLod;    // x: mipLodBias, y: minLod, z: maxLod, w: shader-side max anisotropy
  vec4 lightmap;  // light maps: x intensity (yzw unused)
  // Projection mappings: object space -> proxy space (core ResolvedMapping::toProxy).
  mat4 mapMatrix;
  // Projection mappings / heat map: x MOIRE_MAP_*; y moire::DebugView (0: none); z the draw's
  // first entry in the distortion buffer; w the first vertex of its de-indexed copy.
  uvec4 mapMode;
  vec4 mapParams;  // projection mappings: xy repeat, z the u period (0: none)
  // Environment mapping: x the reflection factor, y its LOD (core reflectionLod).
  vec4 envReflect;
  // Special texture maps. special: x mode (MOIRE_SPECIAL_*), y height space (0 object,
  // 1 world), z scalar source (0 height, 1 radius, 2 TEXCOORD_1.x). specialAxis: xyz the
  // normalised axis, w contour spacing. specialRange: x contour offset, yz the scalar range.
  // specialBoxMin / specialBoxMax: xyz the object-space box the wood volume covers.
  uvec4 special;
  vec4 specialAxis;
  vec4 specialRange;
  vec4 specialBoxMin;
  vec4 specialBoxMax;
  // Emissive materials (emissive.glsl): emissive.rgb is emissiveFactor x emissive strength,
  // emissive.w 1 with an emissive texture. emissiveMode: x its texCoord, y its MOIRE_TEX_* bits,
  // z its address modes (as texMode.y); emissiveLod as texLod; emissiveUv its
  // KHR_texture_transform (as uvTransform).
  vec4 emissive;
  uvec4 emissiveMode;
  vec4 emissiveLod;
  mat4 emissiveUv;
  // render.shading = pbr (pbr.glsl): pbr.x metallicFactor, y roughnessFactor, z the occlusion
  // strength, w 1 with a metallic-roughness texture; pbrMode / pbrLod / pbrUv as the emissive
  // texture's; occlusionMode (w 1 with an occlusion texture) / occlusionLod / occlusionUv the
  // occlusion texture's.
  vec4 pbr;
  uvec4 pbrMode;
  vec4 pbrLod;
  mat4 pbrUv;
  uvec4 occlusionMode;
  vec4 occlusionLod;
  mat4 occlusionUv;
  // Procedural textures (procedural_texture.glsl). procedural: x the pattern (MOIRE_PROC_*), y 1
  // for the analytic filter, z 1 for object space (else the texture coordinate), w octaves.
  // proceduralParams: scale, duty, lacunarity, gain. proceduralOffset: xyz the offset in cells, w
  // the seed (an integer <= 1e6, exact in float). proceduralColorA / B: rgb.
  uvec4 procedural;
  vec4 proceduralParams;
  vec4 proceduralOffset;
  vec4 proceduralColorA;
  vec4 proceduralColorB;
  // Relief mapping (relief.glsl): relief.x linear steps, y binary steps, z scale (float bits),
  // w world units per texture unit (float bits, core reliefWorldPerUv); reliefMode.x
  // moire::ReliefMethod (0 none, 1 relief, 2 pom), y shadow, z silhouette (1 on).
  uvec4 relief;
  uvec4 reliefMode;
  // Normal mapping (normal_map.glsl, glTF 2.0 3.9.3): normalMap.x the normalTexture's scale;
  // normalMode (w 1 with a normal texture) / normalLod / normalUv as the occlusion texture's.
  vec4 normalMap;
  uvec4 normalMode;
  vec4 normalLod;
  mat4 normalUv;
};

struct PushConstants {
  uint drawIndex;
};

#ifdef __cplusplus
}  // namespace moire::gpu::shared
#endif

#endif  // MOIRE_SHARED_H
