#include "gpu/mip_disk_cache.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "gpu/cache_file.hpp"

namespace moire::gpu {
namespace {

namespace fs = std::filesystem;

std::atomic<int> gHits{0}, gRejected{0}, gWrites{0};

// File layout (little-endian, as written by this host): the header below, then the levels.
constexpr char kMagic[8] = {'M', 'O', 'I', 'R', 'E', 'M', 'I', 'P'};
// The files hold the output of recordTextureUpload's blit chain: bump this whenever that chain
// changes (a filter, a level size, a format), so older files are refused instead of served.
constexpr uint32_t kVersion = 1;
struct Header {
  char magic[8];
  uint32_t version;
  uint32_t vendorId, deviceId, driverVersion;
  uint8_t uuid[VK_UUID_SIZE];
  uint32_t width, height, srgb, levels;
  uint64_t bytes;     // of the levels that follow
  uint64_t checksum;  // FNV-1a 64 of those bytes
};

Header headerFor(const MipCacheDevice& d, uint32_t w, uint32_t h, bool srgb) {
  Header hd{};
  std::memcpy(hd.magic, kMagic, sizeof kMagic);
  hd.version = kVersion;
  hd.vendorId = d.vendorId;
  hd.deviceId = d.deviceId;
  hd.driverVersion = d.driverVersion;
  std::memcpy(hd.uuid, d.uuid, VK_UUID_SIZE);
  hd.width = w;
  hd.height = h;
  hd.srgb = srgb ? 1 : 0;
  hd.levels = mipLevelCount(w, h);
  hd.bytes = mipChainBytes(w, h);
  return hd;
}

// Level i's extent and byte offset in a packed chain (spec 12.3.3: max(1, floor(n / 2^i))).
VkExtent3D levelExtent(uint32_t w, uint32_t h, uint32_t i) {
  return {std::max(1u, w >> i), std::max(1u, h >> i), 1};
}

// One buffer <-> image copy region per level, the levels packed in order (mipChainBytes).
std::vector<VkBufferImageCopy> levelCopies(uint32_t w, uint32_t h, uint32_t levels) {
  std::vector<VkBufferImageCopy> copies(levels);
  VkDeviceSize offset = 0;
  for (uint32_t i = 0; i < levels; ++i) {
    copies[i].bufferOffset = offset;
    copies[i].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    copies[i].imageExtent = levelExtent(w, h, i);
    offset += VkDeviceSize{4} * copies[i].imageExtent.width * copies[i].imageExtent.height;
  }
  return copies;
}

}  // namespace

MipCacheStats mipCacheStats() {
  return {gHits.load(), gRejected.load(), gWrites.load()};
}

MipCacheDevice mipCacheDevice(VkPhysicalDevice physical) {
  VkPhysicalDeviceProperties p{};
  vkGetPhysicalDeviceProperties(physical, &p);
  MipCacheDevice d{p.vendorID, p.deviceID, p.driverVersion, {}};
  std::memcpy(d.uuid, p.pipelineCacheUUID, VK_UUID_SIZE);
  return d;
}

std::optional<MipCacheDevice> mipChainFileDevice(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h) ||
      std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    return std::nullopt;
  MipCacheDevice d{h.vendorId, h.deviceId, h.driverVersion, {}};
  std::memcpy(d.uuid, h.uuid, VK_UUID_SIZE);
  return d;
}

std::string mipChainFile(const std::string& cacheDir, uint64_t hash, const Image& img, bool srgb) {
  if (cacheDir.empty()) return {};
  char name[64];
  std::snprintf(name, sizeof name, "%016llx-%dx%d-%s.mips", static_cast<unsigned long long>(hash),
                img.width, img.height, srgb ? "srgb" : "unorm");
  return (fs::path(cacheDir) / "mips" / name).string();
}

size_t mipChainBytes(uint32_t w, uint32_t h) {
  size_t n = 0;
  for (uint32_t i = 0; i < mipLevelCount(w, h); ++i) {
    const VkExtent3D e = levelExtent(w, h, i);
    n += size_t{4} * e.width * e.height;
  }
  return n;
}

namespace {

bool readValid(const std::string& file, const MipCacheDevice& device, const Image& img, bool srgb,
               std::vector<uint8_t>* chain) {
  std::ifstream in(file, std::ios::binary);
  const auto w = static_cast<uint32_t>(img.width), h = static_cast<uint32_t>(img.height);
  const Header want = headerFor(device, w, h, srgb);
  Header got{};
  if (!in.read(reinterpret_cast<char*>(&got), sizeof got)) return false;
  // Every field but the checksum must be this device's, this image's; then the exact size.
  if (std::memcmp(&got, &want, offsetof(Header, checksum)) != 0) return false;
  std::vector<uint8_t> data(static_cast<size_t>(want.bytes));
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
    return false;
  if (in.peek() != std::char_traits<char>::eof()) return false;  // longer than its header says
  if (fnv1a(data.data(), data.size()) != got.checksum) return false;
  // Level 0 is the image itself: another image with the same 64-bit hash is not this one.
  if (img.data.size() > data.size() || !std::equal(img.data.begin(), img.data.end(), data.begin()))
    return false;
  *chain = std::move(data);
  return true;
}

}  // namespace

bool readMipChainFile(const std::string& file, const MipCacheDevice& device, const Image& img,
                      bool srgb, std::vector<uint8_t>* chain) {
  if (file.empty() || img.width <= 0 || img.height <= 0) return false;
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;  // a miss, not a refusal
  if (readValid(file, device, img, srgb, chain)) {
    ++gHits;
    return true;
  }
  ++gRejected;
  return false;
}

void writeMipChainFile(const std::string& file, const MipCacheDevice& device, uint32_t width,
                       uint32_t height, bool srgb, const uint8_t* chain) {
  if (file.empty()) return;
  Header hd = headerFor(device, width, height, srgb);
  hd.checksum = fnv1a(chain, static_cast<size_t>(hd.bytes));
  if (writeCacheFile(file, &hd, sizeof hd, chain, static_cast<size_t>(hd.bytes))) ++gWrites;
}

GpuImage recordChainUpload(VkContext& ctx, VkCommandBuffer cmd, const std::vector<uint8_t>& chain,
                           const Image& img, bool srgb, std::vector<Buffer>& staging,
                           const std::string& name) {
  const auto w = static_cast<uint32_t>(img.width), h = static_cast<uint32_t>(img.height);
  ImageDesc d;
  d.width = w;
  d.height = h;
  d.levels = mipLevelCount(w, h);
  d.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
  d.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
            VK_IMAGE_USAGE_SAMPLED_BIT;
  GpuImage out = createImage(ctx, d, name);
  Buffer& stage = staging.emplace_back(
      createBuffer(ctx, chain.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, name + " staging"));
  std::memcpy(stage.mapped, chain.data(), chain.size());
  const std::vector<VkBufferImageCopy> copies = levelCopies(w, h, d.levels);
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels, VK_PIPELINE_STAGE_2_NONE,
                VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  ctx.passBegin(cmd, "texture upload");
  vkCmdCopyBufferToImage(cmd, stage.buffer.get(), out.image.get(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, d.levels, copies.data());
  ctx.passEnd(cmd, "texture upload");
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  return out;
}

GpuImage recordUploadKeepingChain(VkContext& ctx, VkCommandBuffer cmd, const Image& img, bool srgb,
                                  std::vector<Buffer>& staging, const std::string& name,
                                  PendingMipChain& out) {
  // Every level ends in TRANSFER_SRC_OPTIMAL, written by the upload's copy or a blit.
  GpuImage tex =
      recordTextureUpload(ctx, cmd, img, srgb, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging, name);
  out.width = tex.width;
  out.height = tex.height;
  out.srgb = srgb;
  const std::vector<VkBufferImageCopy> copies = levelCopies(tex.width, tex.height, tex.levels);
  out.readback = createBuffer(ctx, mipChainBytes(tex.width, tex.height),
                              VK_BUFFER_USAGE_TRANSFER_DST_BIT, true, name + " mip chain readback");
  vkCmdCopyImageToBuffer(cmd, tex.image.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                         out.readback.buffer.get(), tex.levels, copies.data());
  transferToHostBarrier(cmd, out.readback.buffer.get());
  // The copy reads every level: then on to the fragment shader.
  barrier(cmd, {tex.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, tex.levels,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  return tex;
}

}  // namespace moire::gpu
