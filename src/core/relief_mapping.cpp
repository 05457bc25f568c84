#include "core/relief_mapping.hpp"

#include <cmath>

#include <glm/geometric.hpp>

#include "core/enum_names.hpp"
#include "core/scene.hpp"

namespace moire {

float reliefWorldPerUv(const Primitive& p, int texCoord, const glm::mat3& uvMatrix,
                       const glm::mat4& world) {
  double worldArea = 0.0, uvArea = 0.0;
  auto uvOf = [&](const Vertex& v) {
    return glm::vec2(uvMatrix * glm::vec3(texCoord == 1 ? v.uv1 : v.uv0, 1.0f));
  };
  for (size_t i = 0; i + 2 < p.indices.size(); i += 3) {
    const Vertex &a = p.vertices[p.indices[i]], &b = p.vertices[p.indices[i + 1]],
                 &c = p.vertices[p.indices[i + 2]];
    const glm::vec3 pa(world * glm::vec4(a.position, 1.0f)),
        pb(world * glm::vec4(b.position, 1.0f)), pc(world * glm::vec4(c.position, 1.0f));
    worldArea += 0.5 * glm::length(glm::cross(pb - pa, pc - pa));
    const glm::vec2 ua = uvOf(a), ub = uvOf(b), uc = uvOf(c);
    const glm::vec2 e1 = ub - ua, e2 = uc - ua;
    uvArea += 0.5 * std::abs(static_cast<double>(e1.x) * e2.y - static_cast<double>(e2.x) * e1.y);
  }
  if (!(uvArea > 0.0) || !std::isfinite(worldArea / uvArea)) return 1.0f;
  return static_cast<float>(std::sqrt(worldArea / uvArea));
}

const NameList& enumNames(ReliefMethod) {
  static const NameList k{"none", "relief", "pom"};
  return k;
}
const char* toString(ReliefMethod m) {
  return enumName(m);
}

}  // namespace moire
