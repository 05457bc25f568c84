#pragma once
// The CPU reference's relief mapping (docs/techniques/relief-mapping.md), written on its own from
// the same rules as shaders/include/relief.glsl: the tangent frame at the shading point, the view
// and light directions in it, the linear search over the depth, binary refinement (relief) or the
// line intersection (pom), the height field's normal, the shadow march and the hit's world
// position. The height map is read as mesh.frag's textureLod(heightTex, uv, 0.0) is: level 0
// through the texture's sampler (ref sampleAtLod, lambda 0).
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/relief_mapping.hpp"
#include "core/sampler.hpp"
#include "ref/mip.hpp"

namespace moire::ref {

// What the march needs of a fragment, all in world space and as interpolated (not normalized).
struct ReliefInputs {
  glm::vec2 uv{0.0f};        // the base colour's texture coordinate
  glm::vec3 position{0.0f};  // the shading point
  glm::vec3 normal{0.0f, 0.0f, 1.0f};
  glm::vec3 tangent{1.0f, 0.0f, 0.0f};
  float sign = 1.0f;                    // the bitangent's sign (Vertex::tangent.w, mirrored items)
  glm::vec3 toEye{0.0f, 0.0f, 1.0f};    // unit, from the point to the eye
  glm::vec3 toLight{0.0f, 0.0f, 1.0f};  // unit
};

struct ReliefHit {
  glm::vec2 uv{0.0f};        // where the ray meets the height field
  glm::vec3 normal{0.0f};    // the height field's normal there, world space, unit
  glm::vec3 position{0.0f};  // the hit in world space (its depth is written)
  float shadow = 1.0f;       // 0 where the height field blocks the light (relief.shadow)
  bool outside = false;      // the hit lies outside [0, 1]^2 (relief.silhouette discards)
};

ReliefHit marchRelief(const ReliefMapping& r, const MipChain& height, const SamplerDesc& sampler,
                      float worldPerUv, const ReliefInputs& in);

}  // namespace moire::ref
