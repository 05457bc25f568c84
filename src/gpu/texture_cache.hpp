#pragma once
// Uploaded textures, light maps and special texture maps, kept on the device across frames and
// found by content: a changed image or mip setting makes a new entry. A frame looks its
// textures up, records the missing uploads into its first command buffer (FrameUploads), and
// commits them once that has completed, so a failed submission leaves no half-made entry.
// Entries that neither this frame nor the one before used are dropped (the viewer's A/B
// comparison renders two settings in turn: at most two frames' textures stay on the device).
#include <compare>
#include <cstdint>
#include <deque>
#include <list>
#include <map>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/special_maps.hpp"
#include "core/texture_settings.hpp"
#include "gpu/mip_disk_cache.hpp"
#include "gpu/resources.hpp"
#include "gpu/special_maps_gpu.hpp"

namespace moire::gpu {

// A texture's identity: its texels (a hash of the bytes), size and format, and what its mip
// chain was made with (the filter matters only to the compute path; the blit chain is always a
// 2x2 box).
struct TextureKey {
  bool lightmap = false;  // a light map (RGBA32F, one level) rather than a base colour texture
  uint64_t hash = 0;
  size_t bytes = 0;
  int width = 0, height = 0;
  bool srgb = false;
  MipGeneration generation = MipGeneration::Blit;
  MipFilter filter = MipFilter::Box;
  auto operator<=>(const TextureKey&) const = default;
};
TextureKey textureKey(const Image& img, bool srgb, const MipSpec& mip);
TextureKey lightmapKey(const ImageF& lm);

// What one frame uploads: made while its first command buffer is recorded, entered into the
// cache by TextureCache::commit after that buffer has completed.
struct FrameUploads {
  std::map<TextureKey, GpuImage> textures;
  struct Special {
    SpecialMaps params;
    SpecialTextures textures;
  };
  std::deque<Special> specials;  // a deque: pointers to its elements stay valid
  std::vector<Buffer> staging;
  std::vector<PendingMipChain> mipChains;  // blit chains to store on disk (mip_disk_cache.hpp)
};

class TextureCache {
 public:
  // A new frame: what it looks up counts as used by it.
  void beginFrame() { ++serial_; }
  // The cached texture (marked used by this frame), else null.
  const GpuImage* find(const TextureKey& key);
  // The special maps of a block: cached, already recorded by this frame, or recorded now into
  // `cmd` (baked on the CPU from the block's parameters alone).
  const SpecialTextures& special(VkContext& ctx, VkCommandBuffer cmd, const SpecialMaps& params,
                                 FrameUploads& up, const std::string& name);
  // After the frame's first submission has completed: its uploads into the cache (and its new
  // blit chains onto disk), then the entries neither this frame nor the one before used are
  // dropped.
  void commit(FrameUploads& up);
  void clear();

 private:
  struct Entry {
    GpuImage image;
    uint64_t lastUse = 0;
  };
  struct SpecialEntry {
    SpecialMaps params;
    SpecialTextures textures;
    uint64_t lastUse = 0;
  };
  std::map<TextureKey, Entry> textures_;
  // A list: erasing destroys an entry (view, image, then memory) instead of move-assigning the
  // next one onto it (which would free the memory before the image).
  std::list<SpecialEntry> specials_;
  uint64_t serial_ = 0;
};

}  // namespace moire::gpu
