#pragma once
// Buffers, images, samplers and texture upload (with the mip chain generated on the GPU).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/image.hpp"
#include "core/sampler.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// Members are destroyed in reverse order: the handle before the memory bound to it.
struct Buffer {
  OwnedMemory memory;
  OwnedBuffer buffer;
  void* mapped = nullptr;  // host-visible buffers stay mapped for their whole life
  VkDeviceSize size = 0;
};

// A buffer of at least `size` bytes (a zero size is rounded up:
// VUID-VkBufferCreateInfo-size-00912). hostVisible: HOST_VISIBLE | HOST_COHERENT and mapped, so
// host writes need no flush.
Buffer createBuffer(VkContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible,
                    const std::string& name);

struct GpuImage {
  OwnedMemory memory;
  OwnedImage image;
  OwnedImageView view;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0, height = 0, levels = 1;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
};

struct ImageDesc {
  uint32_t width = 1, height = 1, levels = 1;
  uint32_t layers = 1;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageUsageFlags usage = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  VkImageCreateFlags flags =
      0;  // CUBE_COMPATIBLE for a cube view (VUID-VkImageViewCreateInfo-image-01003)
  VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D;
};

// A 2D optimal-tiling image in device-local memory with a view of all its levels and layers.
GpuImage createImage(VkContext& ctx, const ImageDesc& desc, const std::string& name);

// One vkCmdPipelineBarrier2 with one image memory barrier (synchronization2, spec 7.6.2).
struct ImageBarrier {
  VkImage image = VK_NULL_HANDLE;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  uint32_t baseLevel = 0, levelCount = VK_REMAINING_MIP_LEVELS;
  VkPipelineStageFlags2 srcStage = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE;
  VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 dstStage = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 dstAccess = VK_ACCESS_2_NONE;
  VkImageLayout newLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  uint32_t layerCount = 1;  // last, so positional initialisers elsewhere stay valid
};
void barrier(VkCommandBuffer cmd, const ImageBarrier& b);
// A buffer barrier from transfer writes to host reads, before the host reads a readback buffer.
void transferToHostBarrier(VkCommandBuffer cmd, VkBuffer buffer);

// Level count of a full chain: floor(log2(max(w, h))) + 1 (spec 12.3.3 "Image Miplevel Sizing").
uint32_t mipLevelCount(uint32_t w, uint32_t h);

// Vulkan format of a texture: R8G8B8A8_SRGB when srgb, else R8G8B8A8_UNORM (docs/RENDERING.md).
VkFormat textureFormat(bool srgb);

// Records the upload of `img` (RGBA8 texels) and the generation of its full mip chain by a
// vkCmdBlitImage chain with VK_FILTER_LINEAR. The staging buffer is appended to `staging` and
// must live until the command buffer has executed. All levels end in `finalLayout`, which must be
// SHADER_READ_ONLY_OPTIMAL (then visible to fragment shaders) or TRANSFER_SRC_OPTIMAL (readback).
// Throws DeviceError when the format lacks the blit / linear-filter features, InputError for an
// image that is not RGBA8 or whose data size does not match.
GpuImage recordTextureUpload(VkContext& ctx, VkCommandBuffer cmd, const Image& img, bool srgb,
                             VkImageLayout finalLayout, std::vector<Buffer>& staging,
                             const std::string& name);

// A compute pass's layouts: one descriptor set with `bindings` (binding number, type; each one
// descriptor visible to compute) and `pushSize` bytes of compute push constants.
struct ComputeLayout {
  OwnedSetLayout set;
  OwnedPipelineLayout layout;
};
ComputeLayout createComputeLayout(
    VkContext& ctx, const std::vector<std::pair<uint32_t, VkDescriptorType>>& bindings,
    uint32_t pushSize, const std::string& name);

// SamplerDesc -> VkSamplerCreateInfo field for field; anisotropy only when the device feature is
// enabled, maxAnisotropy clamped to the device limit.
OwnedSampler createSampler(VkContext& ctx, const SamplerDesc& d, const std::string& name);

}  // namespace moire::gpu
