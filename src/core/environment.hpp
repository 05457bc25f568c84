#pragma once
// Environment mapping in scene renders (docs/techniques/environment-maps.md): the scene file's
// render.environment block, a material's reflection block (extras.moire.reflection / the scene
// file's materials block), and the roughness -> mip LOD rule. Shared contract of both paths
// (shaders/include/reflection.glsl, src/ref/reflection.cpp); the lookups themselves are written
// twice.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include <glm/vec3.hpp>

#include "core/envmap.hpp"
#include "core/ibl.hpp"

namespace moire {

// How a cube environment is read: the native VK_IMAGE_VIEW_TYPE_CUBE lookup (seamless, spec
// "Cube Map Edge Handling"), or the manual lookup that shows the math: the spec's face
// selection written out (envCubeCoord / ref::cubeCoord), then a 2D fetch from that face,
// clamped at the face's own edges (not seamless).
enum class CubeLookup { Native, Faces };

// render.environment (docs/SCENE_FORMAT.md). `map` is loaded by the scene-file reader
// (src/io/scene_file.cpp) from `file`; null: no environment map. Then a reflective material
// reflects the constant background colour (times intensity) and `background` is ignored.
struct EnvironmentSettings {
  std::string file;                   // as resolved (relative to the scene file's folder)
  std::optional<EnvMapType> type;     // absent: from the file (readEnvMap's rules)
  std::shared_ptr<const EnvMap> map;  // sphere frame already set from the fields below
  float intensity = 1.0f;             // multiplies every environment lookup (linear)
  bool background = false;            // draw the map instead of the clear colour
  CubeLookup cubeLookup = CubeLookup::Native;
  SphereFrame sphere;    // render.environment.sphere_direction / sphere_up
  IblSettings lighting;  // render.environment.lighting (render.shading = pbr only)
};

// A material's mirror reflection (Blinn & Newell 1976): colour = mix(shaded base colour,
// intensity * env(r), factor) with r = reflect(v, n), v from the eye to the surface point, n the
// shading normal, both in world space. factor 0: not reflective.
struct ReflectionMaterial {
  float factor = 0.0f;     // [0, 1]
  float roughness = 0.0f;  // [0, 1]: blurrier mip levels (reflectionLod)
  bool reflective() const { return factor > 0.0f; }
};

// The angle one texel of level 0 spans (radians), for the LOD rule: lat-long pi / height (the
// rows span 180 degrees), cube (pi / 2) / N (a face spans 90 degrees), paraboloid pi / N (each
// image spans a hemisphere across its width), sphere 2 pi / N (the disk's diameter spans the
// full 360 degrees of reflected directions, the centre's rate).
inline float envTexelAngle(const EnvMap& m) {
  constexpr float kPi = 3.14159265358979323846f;
  if (m.faces.empty()) return kPi;
  const float w = float(m.faces[0].width), h = float(m.faces[0].height);
  switch (m.type) {
    case EnvMapType::LatLong:
      return kPi / h;
    case EnvMapType::Cube:
      return 0.5f * kPi / w;
    case EnvMapType::Paraboloid:
      return kPi / w;
    case EnvMapType::Sphere:
      return 2.0f * kPi / w;
  }
  return kPi / h;
}

// Number of mip levels of a map's chain: floor(log2(max(w, h))) + 1 (spec "Image Miplevel
// Sizing"); both paths build exactly this many.
inline int envLevelCount(const EnvMap& m) {
  if (m.faces.empty()) return 1;
  int n = std::max(m.faces[0].width, m.faces[0].height), l = 1;
  while (n > 1) n >>= 1, ++l;
  return l;
}

// The roughness -> LOD rule (docs/techniques/environment-maps.md "Reflective materials and the
// background"): roughness r blurs the reflection over a cone of half-angle r * pi / 2 (r = 1: the
// hemisphere, the average of the map), and the mip level whose texels span that angle is chosen:
// lod = log2(r * (pi / 2) / envTexelAngle), clamped to [0, levels - 1]; r = 0 is the mirror (lod
// 0). A box-filtered mip level is a crude stand-in for a lobe (no cosine weighting, no cross-face
// filtering), which is why it is a stated rule rather than a BRDF.
inline float reflectionLod(const EnvMap& m, float roughness) {
  if (!(roughness > 0.0f)) return 0.0f;
  constexpr float kHalfPi = 1.57079632679489661923f;
  const float lod = std::log2(roughness * kHalfPi / envTexelAngle(m));
  return std::clamp(lod, 0.0f, float(envLevelCount(m) - 1));
}

}  // namespace moire
