#pragma once
// Special texture maps ("Special texture maps"): 1D textures (isophotes, toon shading,
// contour lines of height), a 3D wood volume and the colour mapping of a per-vertex scalar by
// pre- or post-classification. A material's `special` block (glTF extras.moire.special, or the
// scene file's materials.<name>.special) fills this struct.
//
// The shared contract of the two renderers: the parameters, and the texel bytes of the 1D
// texture (all mip levels) and of the 3D volume, which bakeTexture1D / bakeWoodVolume make on the
// CPU; the GPU path uploads exactly these bytes, the CPU reference samples exactly these bytes.
// Everything that turns them into pixels (the 1D coordinate, the LOD, filtering, the 3D lookup,
// the classification) is written twice: shaders/include/special_maps.glsl and
// src/ref/special_maps.cpp (docs/techniques/special-maps.md).
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/sampler.hpp"

namespace moire {

// The order is the value in DrawData (MOIRE_SPECIAL_* in shaders/include/shared.h).
enum class SpecialMode {
  None,
  Isophote,            // angle(n, l) / pi into a striped 1D texture; replaces the lighting
  Toon,                // max(n . l, 0) into a 1D ramp of `steps` levels instead of the Lambert term
  Contour,             // (height - offset) / spacing into a 1D texture with one line per period
  Wood,                // a baked 3D wood volume sampled at the object-space position
  PreClassification,   // transfer function per vertex, the colour interpolated
  PostClassification,  // the scalar interpolated, the transfer function per fragment
};
enum class HeightSpace { Object, World };
// The per-vertex scalar of the classification modes: height = dot(object position, axis),
// radius = |object position|, uv1_u = TEXCOORD_1.x (any data a mesh carries there).
enum class ScalarSource { Height, Radius, Uv1U };
enum class WoodAxis { X, Y, Z };

struct SpecialMaps {
  SpecialMode mode = SpecialMode::None;
  int size = 256;       // 1D texels (a power of two), or the wood volume's edge in voxels
  bool mipmaps = true;  // 1D: a box-filtered mip chain, trilinear with the LOD of the 1D coordinate
  int stripes = 8;      // isophote: stripes over [0, pi]; classification: isolines over the range
  float lineWidth = 0.15f;  // fraction of one stripe / contour period drawn in lineColor
  int steps = 4;            // toon: levels of the ramp
  glm::vec3 colorA{0.0f};   // toon dark, classification low end, wood late (dark) wood
  glm::vec3 colorB{
      1.0f};  // isophote/contour background, toon light, classification high, early wood
  glm::vec3 lineColor{0.02f};        // isophote stripes, contour lines, classification isolines
  glm::vec3 axis{0.0f, 1.0f, 0.0f};  // contour / height-scalar direction (normalised on use)
  HeightSpace space = HeightSpace::Object;
  float spacing = 0.25f;  // contour: height between lines
  float offset = 0.0f;    // contour: height of one line
  ScalarSource scalar = ScalarSource::Height;
  glm::vec2 range{0.0f, 1.0f};  // classification: scalar range mapped onto [0, 1]
  float rings = 6.0f;           // wood: rings per unit of normalised radius
  float noise = 0.35f;          // wood: ring distortion amplitude, in rings
  float noiseScale = 3.0f;      // wood: noise lattice cells per normalised unit
  uint32_t seed = 1;            // wood: noise seed
  WoodAxis woodAxis = WoodAxis::Y;
  glm::vec3 boxMin{-1.0f}, boxMax{1.0f};  // wood: the object-space box the volume covers

  bool operator==(const SpecialMaps&) const = default;
};

bool usesTexture1D(SpecialMode m);
bool usesTexture3D(SpecialMode m);
const char* toString(SpecialMode m);

// One level of the 1D texture: RGBA8 UNORM bytes (linear values, no sRGB), width texels.
struct Texture1DLevel {
  int width = 0;
  std::vector<uint8_t> bytes;
};
// The 1D texture of a 1D mode, level 0 then (mipmaps) every level down to 1 texel, each the
// rounded 2:1 box average of the previous one ((a + b + 1) / 2 per channel: the size is a power of
// two, so the average is exact before rounding).
std::vector<Texture1DLevel> bakeTexture1D(const SpecialMaps& s);
// The sampler of that texture: LINEAR / LINEAR / mipmap LINEAR, REPEAT for contour lines (the
// coordinate is unbounded), CLAMP_TO_EDGE otherwise; maxLod = levels - 1.
SamplerDesc texture1DSampler(const SpecialMaps& s, int levels);

// The wood volume: size^3 RGBA8 UNORM texels, x fastest, then y, then z (VkBufferImageCopy with
// tightly packed rows and slices). Voxel (i, j, k) is evaluated at its centre, mapped onto the
// cube [-1, 1]^3; rings are circles around the axis through the volume's centre (woodAxis),
// displaced by two octaves of value noise (valueNoise3).
std::vector<uint8_t> bakeWoodVolume(const SpecialMaps& s);
// Value noise in [0, 1] (Perlin 1985 / Ebert et al., "Texturing and Modeling", ch. 2, "lattice
// value noise"): lattice values from a 32-bit integer hash of (ix, iy, iz, seed) (the PCG hash,
// Jarzynski and Olano 2020, "Hash Functions for GPU Rendering"), interpolated trilinearly with
// the smoothstep fade 3t^2 - 2t^3. Deterministic: integer arithmetic and plain float operations.
float valueNoise3(glm::vec3 p, uint32_t seed);

}  // namespace moire
