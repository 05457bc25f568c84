#include "ref/bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

namespace moire::ref {

namespace {

constexpr int kBins = 16;        // binned SAH (Wald 2007): 16 bins lose little against a full sweep
constexpr int kMaxLeaf = 4;      // triangles per leaf at most (except identical centroids)
constexpr int kSahLevels = 64;   // below this depth, median splits only: bounds the depth
constexpr int kStackSize = 128;  // > kSahLevels + log2(2^31): the traversal stack never overflows
// SAH costs (Wald 2007, eq. 1), in units of one ray/triangle test: a traversal step (two slab
// tests) costs about one triangle test in this implementation.
constexpr float kTraversalCost = 1.0f;

float area(const Aabb& b) {
  if (!b.valid()) return 0.0f;
  const glm::vec3 e = b.max - b.min;
  return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
}

Aabb triBounds(const BvhTriangle& t) {
  Aabb b;
  b.extend(t.p0);
  b.extend(t.p1);
  b.extend(t.p2);
  return b;
}

glm::vec3 centroid(const BvhTriangle& t) {
  return (t.p0 + t.p1 + t.p2) * (1.0f / 3.0f);
}

// The slab test (Kay & Kajiya 1986) with the ray's precomputed reciprocal direction. A zero
// direction component cannot leave its slab: inside it the slab is [-inf, inf], outside a miss
// (written out rather than relying on 0 * inf, which is NaN when the origin lies on the plane).
struct RayBox {
  glm::vec3 o, inv;
  std::array<bool, 3> zero;
  explicit RayBox(const Ray& r) : o(r.origin) {
    for (int a = 0; a < 3; ++a) {
      zero[a] = r.dir[a] == 0.0f;
      inv[a] = zero[a] ? 0.0f : 1.0f / r.dir[a];
    }
  }
  // Entry t of the box clipped to [tMin, tMax], or +inf on a miss.
  float enter(const glm::vec3& lo, const glm::vec3& hi, float tMin, float tMax) const {
    float t0 = tMin, t1 = tMax;
    for (int a = 0; a < 3; ++a) {
      if (zero[a]) {
        if (o[a] < lo[a] || o[a] > hi[a]) return std::numeric_limits<float>::infinity();
        continue;
      }
      float n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
      if (n > f) std::swap(n, f);
      t0 = std::max(t0, n);
      t1 = std::min(t1, f);
    }
    return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
  }
};

}  // namespace

bool intersectTriangle(const Ray& ray, const BvhTriangle& tri, Hit& hit) {
  // Moller & Trumbore 1997: solve o + t d = (1 - u - v) p0 + u p1 + v p2 by Cramer's rule with
  // e1 = p1 - p0, e2 = p2 - p0, P = d x e2, det = e1 . P, T = o - p0, u = T . P / det,
  // Q = T x e1, v = d . Q / det, t = e2 . Q / det.
  const glm::vec3 e1 = tri.p1 - tri.p0, e2 = tri.p2 - tri.p0;
  const glm::vec3 pv = glm::cross(ray.dir, e2);
  const float det = glm::dot(e1, pv);
  if (det == 0.0f || !std::isfinite(det)) return false;  // parallel or degenerate
  const float inv = 1.0f / det;
  const glm::vec3 tv = ray.origin - tri.p0;
  const float u = glm::dot(tv, pv) * inv;
  if (!(u >= 0.0f && u <= 1.0f)) return false;
  const glm::vec3 qv = glm::cross(tv, e1);
  const float v = glm::dot(ray.dir, qv) * inv;
  if (!(v >= 0.0f && u + v <= 1.0f)) return false;
  const float t = glm::dot(e2, qv) * inv;
  if (!(t > ray.tMin && t < ray.tMax)) return false;
  hit.t = t;
  hit.b1 = u;
  hit.b2 = v;
  // det = e1 . (d x e2) = -d . (e1 x e2): det > 0 when the ray travels against the geometric
  // normal, i.e. it sees the counter-clockwise (front) side.
  hit.front = (det > 0.0f) != tri.mirrored;
  return true;
}

Bvh::Bvh(std::vector<BvhTriangle> triangles) : tris_(std::move(triangles)) {
  if (tris_.empty()) return;
  nodes_.reserve(2 * tris_.size());
  build(0, static_cast<int>(tris_.size()), 1);
}

Aabb Bvh::bounds() const {
  Aabb b;
  if (!nodes_.empty()) {
    b.extend(nodes_[0].lo);
    b.extend(nodes_[0].hi);
  }
  return b;
}

int Bvh::build(int begin, int end, int level) {
  depth_ = std::max(depth_, level);
  const int self = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Aabb box, cbox;
  for (int i = begin; i < end; ++i) {
    box.extend(triBounds(tris_[i]));
    cbox.extend(centroid(tris_[i]));
  }
  nodes_[self].lo = box.min;
  nodes_[self].hi = box.max;
  const int n = end - begin;
  auto makeLeaf = [&] {
    nodes_[self].first = begin;
    nodes_[self].count = n;
    return self;
  };
  if (n <= 1) return makeLeaf();
  const glm::vec3 ext = cbox.max - cbox.min;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  int mid = -1;
  if (ext[axis] > 0.0f && level < kSahLevels) {
    // Binned SAH: triangles go to bins by centroid; the cost of each of the kBins - 1 planes
    // between bins is C_trav + (A_L N_L + A_R N_R) / A, against the leaf's N.
    std::array<Aabb, kBins> bb;
    std::array<int, kBins> bc{};
    const float scale = static_cast<float>(kBins) / ext[axis];
    auto binOf = [&](const BvhTriangle& t) {
      const int b = static_cast<int>((centroid(t)[axis] - cbox.min[axis]) * scale);
      return std::clamp(b, 0, kBins - 1);
    };
    for (int i = begin; i < end; ++i) {
      const int b = binOf(tris_[i]);
      ++bc[b];
      bb[b].extend(triBounds(tris_[i]));
    }
    std::array<float, kBins> leftCost{};
    Aabb acc;
    int cnt = 0;
    for (int b = 0; b < kBins - 1; ++b) {
      acc.extend(bb[b]);
      cnt += bc[b];
      leftCost[b] = area(acc) * static_cast<float>(cnt);
    }
    acc = Aabb{};
    cnt = 0;
    float best = std::numeric_limits<float>::infinity();
    int bestPlane = -1;
    for (int b = kBins - 1; b >= 1; --b) {
      acc.extend(bb[b]);
      cnt += bc[b];
      const float c = leftCost[b - 1] + area(acc) * static_cast<float>(cnt);
      if (cnt < n && cnt > 0 && c < best) {
        best = c;
        bestPlane = b;  // bins [0, b) left, [b, kBins) right
      }
    }
    const float a = area(box);
    const float splitCost = kTraversalCost + (a > 0.0f ? best / a : static_cast<float>(n));
    if (n <= kMaxLeaf && splitCost >= static_cast<float>(n)) return makeLeaf();
    if (bestPlane > 0) {
      auto* m = std::partition(tris_.data() + begin, tris_.data() + end,
                               [&](const BvhTriangle& t) { return binOf(t) < bestPlane; });
      mid = static_cast<int>(m - tris_.data());
    }
  } else if (n <= kMaxLeaf) {
    return makeLeaf();
  }
  if (mid <= begin || mid >= end) {
    // Median split on the widest axis (identical centroids, or below kSahLevels): halves by count.
    mid = begin + n / 2;
    std::nth_element(tris_.begin() + begin, tris_.begin() + mid, tris_.begin() + end,
                     [&](const BvhTriangle& x, const BvhTriangle& y) {
                       return centroid(x)[axis] < centroid(y)[axis];
                     });
  }
  build(begin, mid, level + 1);  // the left child is self + 1
  const int right = build(mid, end, level + 1);
  nodes_[self].first = right;
  nodes_[self].count = 0;
  return self;
}

template <bool kAny>
bool Bvh::traverse(const Ray& ray, Hit& best, const RayQuery& query) const {
  if (nodes_.empty()) return false;
  const RayBox rb(ray);
  Ray r = ray;  // tMax shrinks to the best hit so far
  bool found = false;
  std::array<int, kStackSize> stack;
  int sp = 0;
  if (rb.enter(nodes_[0].lo, nodes_[0].hi, r.tMin, r.tMax) ==
      std::numeric_limits<float>::infinity())
    return false;
  stack[sp++] = 0;
  while (sp > 0) {
    const Node& node = nodes_[stack[--sp]];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const BvhTriangle& tri = tris_[i];
        Hit h;
        if (!intersectTriangle(r, tri, h)) continue;
        if (query.cullBackFaces && tri.cullBack && !h.front) continue;
        h.index = i;
        h.draw = tri.draw;
        h.triangle = tri.triangle;
        if (query.accept && !query.accept(h)) continue;
        best = h;
        found = true;
        if (kAny) return true;
        r.tMax = h.t;
      }
      continue;
    }
    // Inner node: both children tested, the nearer one visited first (pushed last).
    const int c0 = static_cast<int>(&node - nodes_.data()) + 1, c1 = node.first;
    const float t0 = rb.enter(nodes_[c0].lo, nodes_[c0].hi, r.tMin, r.tMax);
    const float t1 = rb.enter(nodes_[c1].lo, nodes_[c1].hi, r.tMin, r.tMax);
    constexpr float kMiss = std::numeric_limits<float>::infinity();
    if (t0 <= t1) {
      if (t1 != kMiss) stack[sp++] = c1;
      if (t0 != kMiss) stack[sp++] = c0;
    } else {
      if (t0 != kMiss) stack[sp++] = c0;
      stack[sp++] = c1;
    }
  }
  return found;
}

bool Bvh::closestHit(const Ray& ray, Hit& hit, const RayQuery& query) const {
  Hit h;
  if (!traverse<false>(ray, h, query)) return false;
  hit = h;
  return true;
}

bool Bvh::anyHit(const Ray& ray, const RayQuery& query) const {
  Hit h;
  return traverse<true>(ray, h, query);
}

std::vector<BvhTriangle> sceneTriangles(const Scene& scene, const std::vector<DrawItem>& items,
                                        const std::function<bool(int draw)>& include) {
  std::vector<BvhTriangle> out;
  for (size_t d = 0; d < items.size(); ++d) {
    if (include && !include(static_cast<int>(d))) continue;
    const DrawItem& item = items[d];
    const Primitive& prim = scene.meshes[item.mesh].primitives[item.primitive];
    const bool cull = !materialOf(scene, prim).doubleSided;
    std::vector<glm::vec3> world(prim.vertices.size());
    for (size_t i = 0; i < world.size(); ++i)
      world[i] = glm::vec3(item.world * glm::vec4(prim.vertices[i].position, 1.0f));
    const size_t n = prim.indices.size() / 3;
    for (size_t t = 0; t < n; ++t) {
      const uint32_t i0 = prim.indices[3 * t], i1 = prim.indices[3 * t + 1],
                     i2 = prim.indices[3 * t + 2];
      if (i0 >= world.size() || i1 >= world.size() || i2 >= world.size()) continue;
      BvhTriangle bt;
      bt.p0 = world[i0];
      bt.p1 = world[i1];
      bt.p2 = world[i2];
      bt.draw = static_cast<int>(d);
      bt.triangle = static_cast<int>(t);
      bt.mirrored = item.mirrored;
      bt.cullBack = cull;
      out.push_back(bt);
    }
  }
  return out;
}

}  // namespace moire::ref
