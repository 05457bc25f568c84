#pragma once
// The frame's geometry: every drawn primitive once in one vertex and one index buffer (and,
// for render.debug, each triangle's distortion value), built on the host from the draw order,
// then uploaded into device buffers that are kept while the next frame's geometry is the same.
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/scene.hpp"
#include "core/settings.hpp"
#include "gpu/resources.hpp"

namespace moire::gpu {

// A primitive's place in the shared vertex and index buffers.
struct Range {
  uint32_t firstIndex = 0, indexCount = 0;
  int32_t vertexOffset = 0;
  uint32_t heatOffset = 0;  // render.debug: its first triangle's value in the distortion buffer
};

struct FrameGeometry {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::map<std::pair<int, int>, Range> ranges;  // (mesh, primitive) -> its range
  // render.debug's per-triangle values (core distortionField); one unused value when off (a
  // descriptor must point at a buffer).
  std::vector<float> heat;
  const Range& range(const DrawItem& it) const { return ranges.at({it.mesh, it.primitive}); }
};

// Throws InputError for an index out of range of its primitive's vertices (it would read outside
// the vertex buffer: undefined without robustBufferAccess).
FrameGeometry buildFrameGeometry(const Scene& scene, const std::vector<DrawItem>& items,
                                 const std::vector<int>& order, DebugView debug);

// The device copies, kept across frames: a frame whose vertices, indices and values hash the
// same as the last upload's reuses them (the viewer redraws one scene every frame; only the
// camera and the settings move). A changed scene uploads into fresh buffers; the old ones are
// freed once no frame in flight reads them (the caller waits before calling upload).
class GeometryBuffers {
 public:
  static uint64_t hashOf(const FrameGeometry& g);
  bool holds(uint64_t hash) const { return valid_ && hash == hash_; }
  // Uploads `g` (whose hashOf is `hash`) into fresh buffers unless they hold it already.
  void upload(VkContext& ctx, const FrameGeometry& g, uint64_t hash);
  VkBuffer vertices() const { return vbo_.buffer.get(); }
  VkBuffer indices() const { return ibo_.buffer.get(); }
  VkBuffer heat() const { return heat_.buffer.get(); }
  void release();

 private:
  uint64_t hash_ = 0;
  bool valid_ = false;
  Buffer vbo_, ibo_, heat_;
};

// 64-bit hash of bytes for the content caches (textures, geometry): four independent
// multiply-xor lanes over 8-byte words (about 8 GB/s, against ~1 GB/s for a byte-at-a-time
// hash), folded with the tail and the length, then with `seed`. Not cryptographic.
uint64_t hashBytes(const void* bytes, size_t size, uint64_t seed = 0);

}  // namespace moire::gpu
