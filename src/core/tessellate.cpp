#include "core/tessellate.hpp"

#include <array>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace moire {

namespace {

Vertex lerpVertex(const Vertex& a, const Vertex& b, float t) {
  Vertex v;
  v.position = a.position + (b.position - a.position) * t;
  v.normal = a.normal + (b.normal - a.normal) * t;  // interpolated as the rasterizer would
  v.uv0 = a.uv0 + (b.uv0 - a.uv0) * t;
  v.uv1 = a.uv1 + (b.uv1 - a.uv1) * t;
  v.color = a.color + (b.color - a.color) * t;
  return v;
}

}  // namespace

Scene multiplyTriangles(const Scene& scene, int factor) {
  if (factor < 1) throw std::invalid_argument("multiplyTriangles: factor must be >= 1");
  Scene out = scene;
  if (factor == 1) return out;
  const float n = static_cast<float>(factor);
  for (Mesh& mesh : out.meshes)
    for (Primitive& p : mesh.primitives) {
      std::vector<Vertex> verts;
      std::vector<uint32_t> idx;
      verts.reserve(p.indices.size() / 3 * static_cast<size_t>(factor + 2));
      idx.reserve(p.indices.size() * static_cast<size_t>(factor));
      for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
        std::array<Vertex, 3> v{p.vertices.at(p.indices[t]), p.vertices.at(p.indices[t + 1]),
                                p.vertices.at(p.indices[t + 2])};
        // Rotate (keeping the winding) so that v[0]-v[1] is the longest edge: the fan then has
        // the widest slivers.
        const auto len = [&](int i, int j) { return glm::length(v[i].position - v[j].position); };
        const float e01 = len(0, 1), e12 = len(1, 2), e20 = len(2, 0);
        if (e12 >= e01 && e12 >= e20)
          v = {v[1], v[2], v[0]};
        else if (e20 >= e01 && e20 >= e12)
          v = {v[2], v[0], v[1]};
        const auto base = static_cast<uint32_t>(verts.size());
        for (int i = 0; i <= factor; ++i)
          verts.push_back(lerpVertex(v[0], v[1], static_cast<float>(i) / n));
        verts.push_back(v[2]);
        const uint32_t apex = base + static_cast<uint32_t>(factor) + 1;
        for (int i = 0; i < factor; ++i) {
          idx.push_back(base + static_cast<uint32_t>(i));
          idx.push_back(base + static_cast<uint32_t>(i) + 1);
          idx.push_back(apex);
        }
      }
      p.vertices = std::move(verts);
      p.indices = std::move(idx);
    }
  return out;
}

size_t triangleCount(const Scene& scene) {
  size_t n = 0;
  for (const Mesh& m : scene.meshes)
    for (const Primitive& p : m.primitives) n += p.indices.size() / 3;
  return n;
}

}  // namespace moire
