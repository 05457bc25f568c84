#pragma once
// Procedural textures (docs/techniques/procedural-textures.md): an analytic checker, stripes and
// a sum of octaves of value noise, evaluated per fragment from the texture coordinate or the
// object-space position (no texture fetch), each either point-sampled or analytically
// prefiltered over the pixel's footprint. A material's `procedural` block (glTF
// extras.moire.procedural, or the scene file's materials.<name>.procedural) fills this struct;
// the pattern's colour multiplies the material's base colour (factor x texture x vertex colour).
//
// The shared contract of the two renderers is this struct and valueNoise3's lattice
// (core/special_maps.hpp). The evaluation -- footprint from the fine derivatives, the box-filtered
// pulse trains, the octave fade -- is written twice: shaders/include/procedural_texture.glsl and
// src/ref/procedural_texture.cpp.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace moire {

// The order is the value in DrawData::procedural.x (shaders/include/procedural_texture.glsl).
enum class ProceduralPattern { None, Checker, Stripes, Noise };
// none: the pattern at the shading point (aliases under minification). analytic: the checker /
// stripes box-filtered over the footprint's axis-aligned bounding box (closed form), the noise
// with each octave faded out before it passes the footprint's Nyquist limit.
enum class ProceduralFilter { None, Analytic };
// The coordinate: the base colour's texture coordinate (after its KHR_texture_transform, as the
// texture would be sampled; z = 0) or the object-space position (the mesh's own coordinates).
enum class ProceduralSpace { Uv, Object };

struct ProceduralTexture {
  ProceduralPattern pattern = ProceduralPattern::None;
  ProceduralFilter filter = ProceduralFilter::None;
  ProceduralSpace space = ProceduralSpace::Uv;
  float scale = 8.0f;       // checker cells / stripe periods / noise cells per unit
  glm::vec3 offset{0.0f};   // added after scaling, in cells (moves a cell edge off a plane)
  float duty = 0.5f;        // stripes: fraction of each period in colorA
  int octaves = 6;          // noise: octaves summed
  float lacunarity = 2.0f;  // noise: frequency ratio of successive octaves
  float gain = 0.5f;        // noise: amplitude ratio of successive octaves
  uint32_t seed = 1;        // noise: the lattice's seed (octave k uses seed + k)
  glm::vec3 colorA{0.9f};   // checker even cells, stripes' duty part, noise value 0
  glm::vec3 colorB{0.05f};  // checker odd cells, the rest of a stripe, noise value 1

  bool enabled() const { return pattern != ProceduralPattern::None; }
  bool operator==(const ProceduralTexture&) const = default;
};

// The name lists (the scene file's names, toString). Declared here, not in core/enum_names.hpp:
// that header includes core/settings.hpp, which includes this one through core/scene.hpp; the
// alias is enum_names.hpp's own, redeclared.
using NameList = std::vector<std::string>;
const NameList& enumNames(ProceduralPattern);
const NameList& enumNames(ProceduralFilter);
const NameList& enumNames(ProceduralSpace);
const char* toString(ProceduralPattern p);

}  // namespace moire
