#pragma once
// A bounding-volume hierarchy over world-space triangles, for rays on the CPU: the ray-traced
// reflection reference (docs/techniques/reflection-probes.md) and occlusion rays.
// Plain C++ (no Vulkan). Build: binned surface-area heuristic (Wald 2007, "On fast Construction of
// SAH-based Bounding Volume Hierarchies"; cost C_trav + sum_i A_i/A * N_i * C_isect), 16 bins on
// the widest centroid axis, leaves of at most 4 triangles (median split when every bin is empty but
// one). Traversal: iterative with an explicit stack, nearer child first, ray/box by the slab test
// (Kay & Kajiya 1986) and ray/triangle by Moller & Trumbore (1997, "Fast, Minimum Storage
// Ray/Triangle Intersection").
//
// Usage:
//   const std::vector<DrawItem> items = flatten(scene);
//   Bvh bvh(sceneTriangles(scene, items));
//   Hit h;
//   if (bvh.closestHit({origin, dir}, h)) ... h.draw, h.triangle, h.t, h.b1, h.b2
//   bool blocked = bvh.anyHit({p, toLight, 1e-4f, distance});
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include <glm/vec3.hpp>

#include "core/scene.hpp"

namespace moire::ref {

// One triangle in world space. `draw` indexes the DrawItem list the triangles were made from,
// `triangle` the triangle within its primitive (indices[3 * triangle + k]), so a hit finds the
// vertices and the material again.
struct BvhTriangle {
  glm::vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};
  int draw = -1;
  int triangle = -1;
  // The rasterizer's front face is counter-clockwise (p0, p1, p2) as seen from the viewer, i.e.
  // the geometric normal (p1 - p0) x (p2 - p0) faces the viewer; a mirrored item's winding is
  // reversed (glTF 2.0 3.7.4). `mirrored` flips the sense of Hit::front.
  bool mirrored = false;
  // Back faces are culled by the rasterizer (single-sided material): a query with
  // RayQuery::cullBackFaces skips back-face hits of such triangles.
  bool cullBack = false;
};

struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 dir{0.0f, 0.0f, 1.0f};  // need not be unit length; t is in units of |dir|
  float tMin = 0.0f;
  float tMax = std::numeric_limits<float>::infinity();
};

struct Hit {
  int index = -1;     // into Bvh::triangles()
  int draw = -1;      // BvhTriangle::draw
  int triangle = -1;  // BvhTriangle::triangle
  float t = std::numeric_limits<float>::infinity();
  // Barycentrics of p1 and p2: the hit point is (1 - b1 - b2) p0 + b1 p1 + b2 p2.
  float b1 = 0.0f, b2 = 0.0f;
  bool front = true;  // the ray hit the triangle's front face (the rasterizer's sense)
  bool valid() const { return index >= 0; }
};

// Optional per-query behaviour.
struct RayQuery {
  // Skip back-face hits of triangles with cullBack (what the rasterizer would not draw).
  bool cullBackFaces = false;
  // Called for each candidate hit closer than the best so far (after culling); returning false
  // ignores it (alpha-tested materials, excluded draws). May be empty.
  std::function<bool(const Hit&)> accept;
};

// Moller-Trumbore: true when the ray hits the triangle at t in (ray.tMin, ray.tMax); fills t, b1,
// b2 and front (not index/draw/triangle). Both faces are hit; edges are inclusive (b >= 0), so a
// ray through a shared edge hits at least one of the two triangles.
bool intersectTriangle(const Ray& ray, const BvhTriangle& tri, Hit& hit);

class Bvh {
 public:
  Bvh() = default;
  explicit Bvh(std::vector<BvhTriangle> triangles);

  // The nearest hit with t in (tMin, tMax); false on a miss (hit untouched).
  bool closestHit(const Ray& ray, Hit& hit, const RayQuery& query = {}) const;
  // True when any accepted hit exists with t in (tMin, tMax) (occlusion rays; stops at the first).
  bool anyHit(const Ray& ray, const RayQuery& query = {}) const;

  const std::vector<BvhTriangle>& triangles() const { return tris_; }
  bool empty() const { return tris_.empty(); }
  Aabb bounds() const;
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  int depth() const { return depth_; }

 private:
  struct Node {
    glm::vec3 lo{0.0f}, hi{0.0f};
    // Inner node: `first` is the right child (the left child is this node + 1), count 0.
    // Leaf: triangles [first, first + count) of tris_.
    int32_t first = 0, count = 0;
  };
  template <bool kAny>
  bool traverse(const Ray& ray, Hit& hit, const RayQuery& query) const;
  int build(int begin, int end, int level);

  std::vector<BvhTriangle> tris_;  // reordered so each leaf is a contiguous range
  std::vector<Node> nodes_;
  int depth_ = 0;
};

// The world-space triangles of `items` (flatten(scene)); draw = the index into items. Items for
// which `include` returns false are left out (e.g. the reflective object itself). Indices out of
// range are skipped (the renderers report them).
std::vector<BvhTriangle> sceneTriangles(const Scene& scene, const std::vector<DrawItem>& items,
                                        const std::function<bool(int draw)>& include = {});

}  // namespace moire::ref
