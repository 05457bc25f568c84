#pragma once
// The CPU reference's special texture maps (docs/techniques/special-maps.md): the 1D
// coordinates, the 1D lookups with their LOD, the 3D wood lookup and the classification, written
// on their own from the same rules as shaders/include/special_maps.glsl. The texels both read
// come from core/special_maps (bakeTexture1D, bakeWoodVolume).
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "core/special_maps.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

// What a draw's fragments need of its material's special block, made once per render.
struct SpecialState {
  SpecialMaps p;
  glm::vec3 axis{0.0f, 1.0f, 0.0f};  // p.axis normalised
  MipChain tex1d;                    // 1D modes: a chain of width x 1 levels
  SamplerDesc sampler1d;
  int volumeSize = 0;             // wood: the volume's edge
  std::vector<glm::vec4> volume;  // wood: decoded texels, x fastest
};
SpecialState makeSpecialState(const SpecialMaps& p);

// The angle between unit vectors n and l, acos(n . l), by Abramowitz and Stegun 4.4.46
// (|error| <= 2e-8 rad), acos(-x) = pi - acos(x), with 1 - |n . l| taken as |n -+ l|^2 / 2 (no
// cancellation near the highlight). Both paths evaluate this instead of the library acos: GLSL
// leaves acos's precision to the implementation and Mesa lowers it to a coarser approximation,
// which at 256 texels and a one-texel stripe edge would show as several 8-bit steps.
float angleBetween(glm::vec3 n, glm::vec3 l);

// The 1D coordinate of the per-fragment modes, from the (interpolated, normalised, facing-
// corrected) world normal n and the direction to the light l: isophote angle(n, l) / pi, toon
// max(n . l, 0).
float fragmentCoord(const SpecialState& s, glm::vec3 n, glm::vec3 l);
// The 1D coordinate of the per-vertex modes, computed per vertex and interpolated: contour
// (height - offset) / spacing, with the height along axis in object or world space; the
// classification modes' normalised scalar (scalar - range.x) / (range.y - range.x).
float vertexCoord(const SpecialState& s, glm::vec3 objPos, glm::vec3 worldPos, glm::vec2 uv1);
// The wood volume's texture coordinate: (objPos - boxMin) / (boxMax - boxMin), per vertex and
// interpolated (affine in the position, so the same as per fragment).
glm::vec3 woodCoord(const SpecialState& s, glm::vec3 objPos);

// The 1D lookup with the LOD of spec "LOD Operation" computed from the coordinate's fine
// derivatives within the 2x2 quad (dt/dx along the pixel's row, dt/dy along its column; rho =
// max(|dt/dx|, |dt/dy|) * width, lambda = log2(rho)), then textureLod: the GPU shader computes the
// same lambda itself with dFdxFine / dFdyFine (special_maps.glsl says why fine).
glm::vec4 sample1D(const SpecialState& s, float t, float ddx, float ddy);
// Level 0 only (per-vertex lookups of pre-classification: a vertex has no derivatives).
glm::vec4 sample1DLevel0(const SpecialState& s, float t);
// The volume with LINEAR filtering in three dimensions and CLAMP_TO_EDGE (spec "Texel
// Filtering": i0 = floor(u - 0.5), weights from the fractions, 8 texels), one level.
glm::vec4 sampleVolume(const SpecialState& s, glm::vec3 uvw);

// What a special map does to a fragment's shading (mesh.frag's SpecialResult): `factor`
// multiplies the base colour; toon replaces the Lambert term by `lambert`; isophotes are the
// lighting, so no light is applied (`unlit`).
struct SpecialShade {
  glm::vec3 factor{1.0f};
  bool replaceLambert = false;
  glm::vec3 lambert{0.0f};
  bool unlit = false;
};
// coord, ddx, ddy: the fragment's 1D coordinate (fragmentCoord or the interpolated vertexCoord)
// and its coarse quad derivatives; uvw: the interpolated woodCoord.
SpecialShade specialShade(const SpecialState& s, float coord, float ddx, float ddy, glm::vec3 uvw);

}  // namespace moire::ref
