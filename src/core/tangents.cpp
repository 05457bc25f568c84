#include "core/tangents.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

namespace moire {

namespace {

glm::vec2 uvOf(const Vertex& v, int uvSet) {
  return uvSet == 1 ? v.uv1 : v.uv0;
}

// A unit vector perpendicular to n (n may be zero or unnormalized): the fallback tangent.
glm::vec3 anyPerpendicular(glm::vec3 n) {
  const float len = glm::length(n);
  if (!(len > 0.0f)) return {1.0f, 0.0f, 0.0f};
  n /= len;
  const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(axis - n * glm::dot(axis, n));
}

// The triangle's tangent and bitangent from dP1 = T du1 + B dv1, dP2 = T du2 + B dv2 (Lengyel,
// "Computing Tangent Space Basis Vectors for an Arbitrary Mesh", 2001); false when its UVs (or
// positions) are degenerate.
bool faceFrame(const Vertex& a, const Vertex& b, const Vertex& c, int uvSet, glm::vec3& t,
               glm::vec3& bt) {
  const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
  const glm::vec2 d1 = uvOf(b, uvSet) - uvOf(a, uvSet), d2 = uvOf(c, uvSet) - uvOf(a, uvSet);
  const float det = d1.x * d2.y - d2.x * d1.y;
  if (!(std::abs(det) > 1e-20f) || !std::isfinite(det)) return false;
  t = (e1 * d2.y - e2 * d1.y) / det;
  bt = (e2 * d1.x - e1 * d2.x) / det;
  return std::isfinite(glm::dot(t, t)) && std::isfinite(glm::dot(bt, bt)) && glm::dot(t, t) > 0.0f;
}

// The corner's angle at p between the edges to q and r (mikktspace weights by it).
float cornerAngle(glm::vec3 p, glm::vec3 q, glm::vec3 r) {
  const glm::vec3 u = q - p, v = r - p;
  const float lu = glm::length(u), lv = glm::length(v);
  if (!(lu > 0.0f) || !(lv > 0.0f)) return 0.0f;
  return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0f, 1.0f));
}

}  // namespace

void generateTangents(Primitive& p, int uvSet) {
  // (vertex, handedness) -> summed, angle-weighted tangent; the corners that use it.
  struct Sum {
    glm::vec3 t{0.0f};
    std::vector<size_t> corners;
  };
  std::map<std::pair<uint32_t, bool>, Sum> sums;
  const size_t n = p.indices.size() / 3 * 3;
  for (size_t i = 0; i < n; i += 3) {
    const uint32_t idx[3] = {p.indices[i], p.indices[i + 1], p.indices[i + 2]};
    glm::vec3 ft{0.0f}, fb{0.0f};
    const bool ok =
        faceFrame(p.vertices[idx[0]], p.vertices[idx[1]], p.vertices[idx[2]], uvSet, ft, fb);
    for (int k = 0; k < 3; ++k) {
      const Vertex& v = p.vertices[idx[k]];
      bool positive = true;
      glm::vec3 contrib{0.0f};
      if (ok) {
        // Gram-Schmidt against the vertex normal, then normalized: mikktspace's per-corner vOs.
        const glm::vec3 nrm = glm::length(v.normal) > 0.0f ? glm::normalize(v.normal) : v.normal;
        glm::vec3 t = ft - nrm * glm::dot(nrm, ft);
        const float len = glm::length(t);
        if (len > 0.0f && std::isfinite(len)) {
          t /= len;
          // glTF's v runs down the image, MikkTSpace's (and the normal maps') bitangent up it:
          // w cross(N, T) = -dP/dv, so w = +1 where cross(N, T) opposes dP/dv.
          positive = glm::dot(glm::cross(nrm, t), fb) <= 0.0f;
          contrib = t * cornerAngle(v.position, p.vertices[idx[(k + 1) % 3]].position,
                                    p.vertices[idx[(k + 2) % 3]].position);
        }
      }
      Sum& s = sums[{idx[k], positive}];
      s.t += contrib;
      s.corners.push_back(i + static_cast<size_t>(k));
    }
  }
  // Each (vertex, handedness) group's tangent; the first group of a vertex keeps its index, a
  // second (the other handedness) becomes a copy of the vertex.
  std::vector<bool> used(p.vertices.size(), false);
  for (auto& [key, s] : sums) {
    const uint32_t vi = key.first;
    Vertex v = p.vertices[vi];
    glm::vec3 nrm = glm::length(v.normal) > 0.0f ? glm::normalize(v.normal) : v.normal;
    glm::vec3 t = s.t - nrm * glm::dot(nrm, s.t);
    const float len = glm::length(t);
    t = len > 1e-12f && std::isfinite(len) ? t / len : anyPerpendicular(v.normal);
    v.tangent = glm::vec4(t, key.second ? 1.0f : -1.0f);
    uint32_t target = vi;
    if (used[vi]) {
      target = static_cast<uint32_t>(p.vertices.size());
      p.vertices.push_back(v);
    } else {
      used[vi] = true;
      p.vertices[vi] = v;
    }
    for (size_t c : s.corners) p.indices[c] = target;
  }
  // Vertices no triangle uses: a valid frame all the same.
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i]) p.vertices[i].tangent = glm::vec4(anyPerpendicular(p.vertices[i].normal), 1.0f);
}

}  // namespace moire
