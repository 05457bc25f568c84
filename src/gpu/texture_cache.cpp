#include "gpu/texture_cache.hpp"

#include <algorithm>

#include "gpu/frame_geometry.hpp"

namespace moire::gpu {

TextureKey textureKey(const Image& img, bool srgb, const MipSpec& mip) {
  TextureKey k;
  k.hash = hashBytes(img.data.data(), img.data.size());
  k.bytes = img.data.size();
  k.width = img.width;
  k.height = img.height;
  k.srgb = srgb;
  k.generation = mip.generation;
  k.filter = mip.generation == MipGeneration::Compute ? mip.filter : MipFilter::Box;
  return k;
}

TextureKey lightmapKey(const ImageF& lm) {
  TextureKey k;
  k.lightmap = true;
  k.bytes = lm.pixels.size() * sizeof(float);
  k.hash = hashBytes(lm.pixels.data(), k.bytes);
  k.width = lm.width;
  k.height = lm.height;
  return k;
}

const GpuImage* TextureCache::find(const TextureKey& key) {
  auto it = textures_.find(key);
  if (it == textures_.end()) return nullptr;
  it->second.lastUse = serial_;
  return &it->second.image;
}

const SpecialTextures& TextureCache::special(VkContext& ctx, VkCommandBuffer cmd,
                                             const SpecialMaps& params, FrameUploads& up,
                                             const std::string& name) {
  const auto same = [&](const auto& c) { return c.params == params; };
  if (auto it = std::find_if(specials_.begin(), specials_.end(), same); it != specials_.end()) {
    it->lastUse = serial_;
    return it->textures;
  }
  if (auto it = std::find_if(up.specials.begin(), up.specials.end(), same); it != up.specials.end())
    return it->textures;
  up.specials.push_back({params, recordSpecialUpload(ctx, cmd, params, up.staging, name)});
  return up.specials.back().textures;
}

void TextureCache::commit(FrameUploads& up) {
  // A texture another frame in flight uploaded too: the entry already made stays (a frame in
  // flight may be reading it); this frame's copy goes with `up`.
  for (auto& [key, image] : up.textures)
    textures_.try_emplace(key, Entry{std::move(image), serial_});
  up.textures.clear();
  for (FrameUploads::Special& s : up.specials)
    specials_.push_back({s.params, std::move(s.textures), serial_});
  up.specials.clear();
  up.staging.clear();
  for (const PendingMipChain& m : up.mipChains)
    writeMipChainFile(m.file, m.device, m.width, m.height, m.srgb,
                      static_cast<const uint8_t*>(m.readback.mapped));
  up.mipChains.clear();
  std::erase_if(textures_, [&](const auto& e) { return e.second.lastUse + 1 < serial_; });
  std::erase_if(specials_, [&](const SpecialEntry& c) { return c.lastUse + 1 < serial_; });
}

void TextureCache::clear() {
  textures_.clear();
  specials_.clear();
}

}  // namespace moire::gpu
