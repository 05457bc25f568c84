#include "gpu/frame_geometry.hpp"

#include <cstring>
#include <string>

#include "core/distortion_field.hpp"
#include "core/error.hpp"

namespace moire::gpu {

uint64_t hashBytes(const void* bytes, size_t size, uint64_t seed) {
  const auto* data = static_cast<const uint8_t*>(bytes);
  constexpr uint64_t kMul = 0x9E3779B97F4A7C15ull;  // 2^64 / golden ratio
  uint64_t lane[4] = {1, 2, 3, 4};
  const size_t words = size / 8;
  size_t i = 0;
  for (; i + 4 <= words; i += 4)
    for (size_t l = 0; l < 4; ++l) {
      uint64_t w = 0;
      std::memcpy(&w, data + 8 * (i + l), 8);
      lane[l] = (lane[l] ^ w) * kMul;
      lane[l] ^= lane[l] >> 29;
    }
  uint64_t h = size;
  for (size_t b = 8 * i; b < size; ++b) h = (h ^ data[b]) * kMul;
  for (uint64_t l : lane) h = ((h ^ l) * kMul) ^ (h >> 31);
  return seed == 0 ? h : ((h ^ seed) * kMul) ^ (h >> 31);
}

namespace {

void checkIndices(const Scene& scene, const DrawItem& it, const Primitive& p) {
  for (uint32_t x : p.indices)
    if (x >= p.vertices.size())
      throw InputError(scene.sourcePath,
                       "meshes[" + std::to_string(it.mesh) + "].primitives[" +
                           std::to_string(it.primitive) + "]",
                       "index " + std::to_string(x) + " out of range of " +
                           std::to_string(p.vertices.size()) + " vertices");
}

}  // namespace

FrameGeometry buildFrameGeometry(const Scene& scene, const std::vector<DrawItem>& items,
                                 const std::vector<int>& order, DebugView debug) {
  FrameGeometry g;
  // render.debug: every primitive drawn de-indexed (3 vertices per triangle) so that mesh.vert
  // finds the triangle from gl_VertexIndex; its values (core distortionField) in one buffer.
  const bool heatMap = debug != DebugView::None;
  for (int i : order) {
    const DrawItem& it = items[static_cast<size_t>(i)];
    const auto key = std::make_pair(it.mesh, it.primitive);
    if (g.ranges.count(key)) continue;
    const Primitive& p =
        scene.meshes[static_cast<size_t>(it.mesh)].primitives[static_cast<size_t>(it.primitive)];
    checkIndices(scene, it, p);
    Range r;
    r.firstIndex = static_cast<uint32_t>(g.indices.size());
    r.indexCount = static_cast<uint32_t>(p.indices.size() / 3 * 3);
    r.vertexOffset = static_cast<int32_t>(g.vertices.size());
    if (heatMap) {
      r.heatOffset = static_cast<uint32_t>(g.heat.size());
      const Material& pm = materialOf(scene, p);
      const std::vector<float> field = distortionField(p, pm.baseColorTexture.texCoord, debug);
      g.heat.insert(g.heat.end(), field.begin(), field.end());
      for (uint32_t k = 0; k < r.indexCount; ++k) {
        g.vertices.push_back(p.vertices[p.indices[k]]);
        g.indices.push_back(k);
      }
    } else {
      g.vertices.insert(g.vertices.end(), p.vertices.begin(), p.vertices.end());
      g.indices.insert(g.indices.end(), p.indices.begin(), p.indices.begin() + r.indexCount);
    }
    g.ranges[key] = r;
  }
  if (g.heat.empty()) g.heat.push_back(0.0f);
  return g;
}

uint64_t GeometryBuffers::hashOf(const FrameGeometry& g) {
  uint64_t h = hashBytes(g.vertices.data(), g.vertices.size() * sizeof(Vertex));
  h = hashBytes(g.indices.data(), g.indices.size() * sizeof(uint32_t), h);
  return hashBytes(g.heat.data(), g.heat.size() * sizeof(float), h);
}

void GeometryBuffers::upload(VkContext& ctx, const FrameGeometry& g, uint64_t h) {
  const size_t vb = g.vertices.size() * sizeof(Vertex), ib = g.indices.size() * sizeof(uint32_t),
               hb = g.heat.size() * sizeof(float);
  if (holds(h)) return;
  release();
  // Host-visible, coherent buffers: host writes before vkQueueSubmit2 are visible to the device
  // without a barrier (spec "Host Write Ordering Guarantees").
  vbo_ = createBuffer(ctx, vb, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true, "vertices");
  ibo_ = createBuffer(ctx, ib, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true, "indices");
  heat_ = createBuffer(ctx, hb, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true, "distortion values");
  if (vb) std::memcpy(vbo_.mapped, g.vertices.data(), vb);
  if (ib) std::memcpy(ibo_.mapped, g.indices.data(), ib);
  std::memcpy(heat_.mapped, g.heat.data(), hb);
  hash_ = h;
  valid_ = true;
}

void GeometryBuffers::release() {
  { Buffer a = std::move(vbo_), b = std::move(ibo_), c = std::move(heat_); }
  vbo_ = Buffer{};
  ibo_ = Buffer{};
  heat_ = Buffer{};
  valid_ = false;
}

}  // namespace moire::gpu
