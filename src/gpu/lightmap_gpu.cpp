#include "gpu/lightmap_gpu.hpp"

#include <cstring>

#include "core/error.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

namespace {
constexpr VkFormat kLightmapFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
}

GpuImage recordLightmapUpload(VkContext& ctx, VkCommandBuffer cmd, const ImageF& img,
                              std::vector<Buffer>& staging, const std::string& name) {
  if (img.empty() ||
      img.pixels.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height) * 4u)
    throw InputError(name, "", "light map image is empty or its size does not match");
  VkFormatProperties fp{};
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kLightmapFormat, &fp);
  const VkFormatFeatureFlags need =
      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if ((fp.optimalTilingFeatures & need) != need)
    throw DeviceError("light maps need linear filtering of R32G32B32A32_SFLOAT, which " +
                      ctx.caps().name + " does not support");
  ImageDesc d;
  d.width = static_cast<uint32_t>(img.width);
  d.height = static_cast<uint32_t>(img.height);
  d.format = kLightmapFormat;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  GpuImage out = createImage(ctx, d, name);
  const VkDeviceSize bytes = img.pixels.size() * sizeof(float);
  staging.push_back(
      createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, name + " staging"));
  std::memcpy(staging.back().mapped, img.pixels.data(), bytes);
  // New image: UNDEFINED -> TRANSFER_DST for the copy, then -> SHADER_READ_ONLY for the fragment
  // shader (synchronization2, spec 7.6.2).
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {d.width, d.height, 1};
  vkCmdCopyBufferToImage(cmd, staging.back().buffer.get(), out.image.get(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
  return out;
}

OwnedSampler createLightmapSampler(VkContext& ctx, const std::string& name) {
  SamplerDesc d;  // bilinear at level 0, CLAMP_TO_EDGE (docs/techniques/light-maps.md)
  d.mipmapMode = MipmapMode::Nearest;
  d.addressModeU = d.addressModeV = d.addressModeW = AddressMode::ClampToEdge;
  d.maxLod = 0.0f;
  return createSampler(ctx, d, name);
}

}  // namespace moire::gpu
