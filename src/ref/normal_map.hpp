#pragma once
// Normal mapping on the CPU reference (glTF 2.0 3.9.3 normalTexture; docs/techniques/
// pbr-materials.md "Normal mapping"): the shading normal from a tangent-space normal map. Written
// from the spec, independently of shaders/include/normal_map.glsl.
#include <glm/vec3.hpp>

namespace moire::ref {

// The world-space shading normal. normal: the interpolated world normal (any length);
// tangent / sign: the interpolated world tangent and the bitangent's sign (mesh.vert's vTangent);
// texel: the normal map's linear RGB; scale: normalTexture.scale.
//
// glTF 2.0 3.9.3: the tangent-space normal is normalize((2 rgb - 1) * (scale, scale, 1)), its X
// along the tangent, Y along the bitangent sign * cross(N, T) (3.7.2.1 TANGENT), Z along N. The
// tangent is made orthogonal to the normalized N first (Gram-Schmidt), as MikkTSpace's per-pixel
// frame (Mikkelsen 2008, 4.2). A tangent parallel to N or zero, or a zero tangent-space vector,
// leaves N (never a NaN).
glm::vec3 mappedNormal(glm::vec3 normal, glm::vec3 tangent, float sign, glm::vec3 texel,
                       float scale);

}  // namespace moire::ref
