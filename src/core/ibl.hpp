#pragma once
// Image-based lighting (docs/techniques/image-based-lighting.md): the maps precomputed from
// render.environment for render.shading = pbr, and the rules both paths bake them by. The bake is
// written twice, in GLSL compute shaders (shaders/ibl_*.comp, gpu/ibl_gpu.cpp) and in C++
// (src/ref/ibl.cpp), never shared; this header holds only the contract: sizes, level rules and
// the result's layout.
//
//   source      the environment resampled to a cube of `sourceSize` (any of the four map types,
//               through the conversions of docs/techniques/environment-maps.md, read at the LOD
//               whose texels match the cube's so a large map does not alias), with its blit chain;
//   irradiance  E(n) = integral of L(w) max(0, n.w) dw, as a cube of `irradianceSize` (an exact
//               quadrature over the source level of that size: every texel, its solid angle) and
//               as the 9 spherical-harmonic coefficients of L (Ramamoorthi & Hanrahan 2001);
//   specular    the GGX-prefiltered radiance (Karis 2013, "Real Shading in Unreal Engine 4": the
//               split sum's first factor, N = V = R), one roughness per mip level, importance
//               sampled with the source LOD chosen from the sample's PDF (Krivanek & Colbert 2008,
//               "Real-time Shading with Filtered Importance Sampling");
//   lut         the split sum's second factor: A (scale on F0) and B (bias) of
//               integral f/F (F0 (1 - Fc) + Fc) cos, Fc = (1 - v.h)^5, per (n.v, roughness), for
//               moire's BRDF (src/ref/pbr.hpp: GGX D, the separable Smith V); and the diffuse
//               term's Fresnel weight, the cosine-weighted mean of 1 - F_dielectric(v.h).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/envmap.hpp"
#include "core/image.hpp"

namespace moire {

// How the diffuse term reads the irradiance: the cube map, or the 9 SH coefficients evaluated
// per pixel (docs/techniques/image-based-lighting.md compares them).
enum class IrradianceMode { Cube, Sh9 };

// render.environment.lighting (docs/SCENE_FORMAT.md).
struct IblSettings {
  bool enabled = false;
  float intensity = 1.0f;    // multiplies the precomputed lighting (linear)
  float rotationDeg = 0.0f;  // the environment turned about +y (right-handed), degrees
  IrradianceMode irradiance = IrradianceMode::Sh9;
  int sourceSize = 128;       // face size of the source cube
  int irradianceSize = 32;    // face size of the irradiance cube (and of its quadrature level)
  int specularSize = 128;     // face size of specular level 0
  int specularSamples = 128;  // GGX samples per specular texel
  int lutSize = 64;           // the LUT is lutSize x lutSize
  int lutSamples = 512;       // GGX samples per LUT texel
};

// The result of a bake (both paths return it; the GPU path reads its images back for the tests).
struct IblMaps {
  std::vector<EnvMap> source;     // the source cube's chain (level 0 first)
  EnvMap irradiance;              // cube, irradianceSize
  std::array<glm::vec3, 9> sh{};  // L_lm of the radiance, order (0,0) (1,-1) (1,0) (1,1) (2,-2)
                                  // (2,-1) (2,0) (2,1) (2,2)
  std::vector<EnvMap> specular;   // cubes, level l has face size specularSize >> l
  // r = A, g = B, b = the diffuse Fresnel weight; texel (i, j) at n.v = i / (size - 1),
  // roughness = j / (size - 1).
  ImageF lut;
};

// Number of specular levels: the chain down to 4x4 faces (below that a face cannot hold a lobe
// of any width), at least 1.
inline int iblSpecularLevels(int specularSize) {
  int levels = 1;
  for (int s = specularSize; s > 4; s >>= 1) ++levels;
  return levels;
}

// Roughness of specular level l of `levels`: evenly spaced, level 0 the mirror, the last level
// roughness 1 (so that the shader's lod = roughness (levels - 1) is linear in roughness).
inline float iblLevelRoughness(int level, int levels) {
  return levels <= 1 ? 0.0f : float(level) / float(levels - 1);
}

// The LOD of `env` whose texel angle (envTexelAngle) matches a cube face of `size`: the source
// cube is resampled there (0 when the map is no finer than the cube).
float iblSourceLod(const EnvMap& env, int size);

// The first level of a cube chain of face size `size` whose faces are at most `target` wide.
inline int iblLevelAtMost(int size, int target) {
  int level = 0;
  while (size > target && size > 1) size >>= 1, ++level;
  return level;
}

// Throws InputError (file, "render.environment.lighting.<field>") for a size or count out of range.
void checkIblSettings(const IblSettings& s, const std::string& file);

}  // namespace moire
