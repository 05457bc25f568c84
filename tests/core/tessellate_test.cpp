// multiplyTriangles (moire bench's ten-times-the-triangles rows): N times the triangles, the same
// surface (area, bounds, attribute values at the corners), the same winding.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "core/tessellate.hpp"

namespace {

moire::Scene oneTriangle() {
  moire::Scene s;
  moire::Primitive p;
  moire::Vertex a, b, c;
  a.position = {0, 0, 0};
  b.position = {4, 0, 0};  // a-b is the longest edge only after a rotation: c-a is longer
  c.position = {0, 5, 0};
  a.uv0 = {0, 0};
  b.uv0 = {1, 0};
  c.uv0 = {0, 1};
  p.vertices = {a, b, c};
  p.indices = {0, 1, 2};
  moire::Mesh m;
  m.primitives.push_back(p);
  s.meshes.push_back(m);
  return s;
}

glm::vec3 normalOf(const moire::Primitive& p, size_t t) {
  const glm::vec3 a = p.vertices[p.indices[t]].position, b = p.vertices[p.indices[t + 1]].position,
                  c = p.vertices[p.indices[t + 2]].position;
  return glm::cross(b - a, c - a);
}

}  // namespace

TEST(Tessellate, TenTimesTheTrianglesSameAreaAndWinding) {
  const moire::Scene in = oneTriangle();
  const moire::Scene out = moire::multiplyTriangles(in, 10);
  ASSERT_EQ(moire::triangleCount(out), 10u);
  const moire::Primitive& p = out.meshes[0].primitives[0];
  const glm::vec3 n0 = normalOf(in.meshes[0].primitives[0], 0);
  float area = 0.0f;
  for (size_t t = 0; t < p.indices.size(); t += 3) {
    const glm::vec3 n = normalOf(p, t);
    EXPECT_GT(glm::dot(n, n0), 0.0f) << "triangle " << t / 3 << " flipped its winding";
    area += 0.5f * glm::length(n);
  }
  // Original area 0.5 * 4 * 5 = 10; float sums of ten pieces stay within 1e-4 of it.
  EXPECT_NEAR(area, 10.0f, 1e-4f);
  // Attributes are interpolated linearly: uv0 stays the affine function of position it was.
  for (const moire::Vertex& v : p.vertices) {
    EXPECT_NEAR(v.uv0.x, v.position.x / 4.0f, 1e-6f);
    EXPECT_NEAR(v.uv0.y, v.position.y / 5.0f, 1e-6f);
  }
}

TEST(Tessellate, FactorOneIsTheSameScene) {
  const moire::Scene in = oneTriangle();
  const moire::Scene out = moire::multiplyTriangles(in, 1);
  EXPECT_EQ(out.meshes[0].primitives[0].indices, in.meshes[0].primitives[0].indices);
  EXPECT_THROW(moire::multiplyTriangles(in, 0), std::invalid_argument);
}
