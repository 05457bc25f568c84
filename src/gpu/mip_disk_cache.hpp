#pragma once
// Mip chains the device built with its blit chain, kept on disk (<cache dir>/mips/) so that a
// later process uploads the levels instead of blitting them. Why: lavapipe 22.3 compiles the
// shaders behind vkCmdBlitImage with LLVM in every process (they are not in Mesa's shader
// cache): most of the first frame of a small textured render, ~30 % of a warm `moire render`
// at 64x64 (docs/PERFORMANCE.md, "Start-up"). A file holds what this device's blits made,
// identified by the device (vendor, device, driver version, pipelineCacheUUID), the format and
// the texels themselves (level 0 is stored and compared), with an FNV-1a checksum of the levels,
// so a hit uploads exactly the chain the blits would make, and a file that is corrupt, cut, from
// another device or driver, or another image is ignored and written again.
// $MOIRE_CACHE=0 turns this cache off with the others (resolveCacheDir).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/image.hpp"
#include "gpu/resources.hpp"

namespace moire::gpu {

// What the cache did in this process (for tests): chains read, files refused, files written.
struct MipCacheStats {
  int hits = 0, rejected = 0, writes = 0;
};
MipCacheStats mipCacheStats();

// The device identity a chain belongs to (from vkGetPhysicalDeviceProperties).
struct MipCacheDevice {
  uint32_t vendorId = 0, deviceId = 0, driverVersion = 0;
  uint8_t uuid[VK_UUID_SIZE] = {};
};
MipCacheDevice mipCacheDevice(VkPhysicalDevice physical);

// The device a file says it was made by, when it has a header at all (for tests).
std::optional<MipCacheDevice> mipChainFileDevice(const std::string& file);

// The file of `img`'s chain (`hash`: TextureKey::hash of its texels) under `cacheDir`.
std::string mipChainFile(const std::string& cacheDir, uint64_t hash, const Image& img, bool srgb);

// Bytes of the whole chain of a w x h RGBA8 image (every level, max(1, n >> i), tightly packed).
size_t mipChainBytes(uint32_t w, uint32_t h);

// The stored chain of `img` when the file is valid for it and for `device`; else false.
bool readMipChainFile(const std::string& file, const MipCacheDevice& device, const Image& img,
                      bool srgb, std::vector<uint8_t>* chain);
// Writes the chain (temporary file, then rename); a failure costs the next start-up time only.
// `chain` holds mipChainBytes(width, height) bytes, level 0 first.
void writeMipChainFile(const std::string& file, const MipCacheDevice& device, uint32_t width,
                       uint32_t height, bool srgb, const uint8_t* chain);

// A texture whose levels are `chain` (one copy from one staging buffer), ending in
// SHADER_READ_ONLY_OPTIMAL for the fragment shader.
GpuImage recordChainUpload(VkContext& ctx, VkCommandBuffer cmd, const std::vector<uint8_t>& chain,
                           const Image& img, bool srgb, std::vector<Buffer>& staging,
                           const std::string& name);

// A chain to store once the frame's first submission has completed.
struct PendingMipChain {
  std::string file;
  MipCacheDevice device;
  uint32_t width = 0, height = 0;
  bool srgb = false;
  Buffer readback;  // every level, host-visible
};

// The blit-chain upload of recordTextureUpload, then every level copied into `out.readback`,
// ending in SHADER_READ_ONLY_OPTIMAL.
GpuImage recordUploadKeepingChain(VkContext& ctx, VkCommandBuffer cmd, const Image& img, bool srgb,
                                  std::vector<Buffer>& staging, const std::string& name,
                                  PendingMipChain& out);

}  // namespace moire::gpu
