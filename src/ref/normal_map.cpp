#include "ref/normal_map.hpp"

#include <glm/geometric.hpp>

namespace moire::ref {

glm::vec3 mappedNormal(glm::vec3 normal, glm::vec3 tangent, float sign, glm::vec3 texel,
                       float scale) {
  const glm::vec3 n = glm::normalize(normal);
  // Gram-Schmidt: T without its component along N.
  const glm::vec3 t0 = tangent - glm::dot(n, tangent) * n;
  const float tl = glm::length(t0);
  if (!(tl > 1e-6f)) return n;
  const glm::vec3 t = t0 / tl;
  const glm::vec3 b = (sign < 0.0f ? -1.0f : 1.0f) * glm::cross(n, t);
  // The texel decoded: [0, 1] -> [-1, 1], X and Y scaled. (t, b, n) is orthonormal, so the world
  // vector's length is the tangent-space vector's and one normalization does for both.
  const float x = (2.0f * texel.x - 1.0f) * scale, y = (2.0f * texel.y - 1.0f) * scale;
  const float z = 2.0f * texel.z - 1.0f;
  const glm::vec3 w = x * t + y * b + z * n;
  const float wl = glm::length(w);
  return wl > 0.0f ? w / wl : n;
}

}  // namespace moire::ref
