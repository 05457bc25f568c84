#include "gpu/env_images.hpp"

#include <algorithm>
#include <cstring>

#include "core/error.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

GpuImage createLayered(VkContext& ctx, uint32_t w, uint32_t h, uint32_t layers, bool cube,
                       VkImageUsageFlags usage, const std::string& name, uint32_t levels) {
  ImageDesc d;
  d.width = w;
  d.height = h;
  d.levels = levels;
  d.layers = layers;
  d.format = kEnvFormat;
  d.usage = usage;
  d.flags = cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
  d.viewType = cube ? VK_IMAGE_VIEW_TYPE_CUBE : VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  return createImage(ctx, d, name);
}

void layersBarrier(VkCommandBuffer cmd, VkImage image, VkPipelineStageFlags2 srcStage,
                   VkAccessFlags2 srcAccess, VkImageLayout oldLayout,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                   VkImageLayout newLayout, uint32_t baseLevel, uint32_t levelCount) {
  ImageBarrier b;
  b.image = image;
  b.baseLevel = baseLevel;
  b.levelCount = levelCount;
  b.layerCount = VK_REMAINING_ARRAY_LAYERS;
  b.srcStage = srcStage;
  b.srcAccess = srcAccess;
  b.oldLayout = oldLayout;
  b.dstStage = dstStage;
  b.dstAccess = dstAccess;
  b.newLayout = newLayout;
  barrier(cmd, b);
}

void recordPlaceholderClear(VkCommandBuffer cmd, VkImage image, VkPipelineStageFlags2 dstStage) {
  layersBarrier(cmd, image, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_NONE,
                VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  const VkClearColorValue zero{};
  const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0,
                                      VK_REMAINING_ARRAY_LAYERS};
  vkCmdClearColorImage(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
  layersBarrier(cmd, image, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, dstStage, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void checkEnvMap(const EnvMap& in) {
  const int n = in.type == EnvMapType::Cube ? 6 : in.type == EnvMapType::Paraboloid ? 2 : 1;
  if (int(in.faces.size()) != n)
    throw InputError("", "envmap",
                     std::string(toString(in.type)) + " map needs " + std::to_string(n) +
                         " images, got " + std::to_string(in.faces.size()));
  for (const ImageF& f : in.faces)
    if (f.width != in.faces[0].width || f.height != in.faces[0].height || f.empty())
      throw InputError("", "envmap", "the images of a map must be non-empty and of one size");
  if (in.type == EnvMapType::Cube && in.faces[0].width != in.faces[0].height)
    throw InputError("", "envmap", "cube faces must be square");
}

void recordBlitChain(VkCommandBuffer cmd, VkImage im, uint32_t sw, uint32_t sh, uint32_t layers,
                     uint32_t levels, VkPipelineStageFlags2 dstStage) {
  constexpr VkPipelineStageFlags2 kCopy = VK_PIPELINE_STAGE_2_COPY_BIT;
  constexpr VkPipelineStageFlags2 kBlit = VK_PIPELINE_STAGE_2_BLIT_BIT;
  // Level l from level l - 1 by a LINEAR blit over all layers (each face on its own, spec
  // "Image Copies with Scaling"), then level l - 1 to the shader.
  for (uint32_t l = 1; l < levels; ++l) {
    layersBarrier(cmd, im, kCopy | kBlit, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kBlit, VK_ACCESS_2_TRANSFER_READ_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, l - 1, 1);
    VkImageBlit2 region{VK_STRUCTURE_TYPE_IMAGE_BLIT_2};
    region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l - 1, 0, layers};
    region.srcOffsets[1] = {int32_t(std::max(1u, sw >> (l - 1))),
                            int32_t(std::max(1u, sh >> (l - 1))), 1};
    region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, layers};
    region.dstOffsets[1] = {int32_t(std::max(1u, sw >> l)), int32_t(std::max(1u, sh >> l)), 1};
    VkBlitImageInfo2 bi{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2};
    bi.srcImage = im;
    bi.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    bi.dstImage = im;
    bi.dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    bi.regionCount = 1;
    bi.pRegions = &region;
    bi.filter = VK_FILTER_LINEAR;
    vkCmdBlitImage2(cmd, &bi);
    layersBarrier(cmd, im, kBlit, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dstStage,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  l - 1, 1);
  }
  // The last level (level 0 without a chain): the copy's or the blit's writes -> the shader.
  layersBarrier(cmd, im, kCopy | kBlit, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, dstStage, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, levels - 1, 1);
}

GpuEnvironment recordEnvironmentUpload(VkContext& c, VkCommandBuffer cmd, const EnvMap& in,
                                       bool mipChain, VkPipelineStageFlags2 dstStage,
                                       std::vector<Buffer>& staging, const std::string& name) {
  checkEnvMap(in);
  const bool cube = in.type == EnvMapType::Cube;
  const auto sw = static_cast<uint32_t>(in.faces[0].width);
  const auto sh = static_cast<uint32_t>(in.faces[0].height);
  const auto layers = static_cast<uint32_t>(in.faces.size());
  const VkPhysicalDeviceLimits& lim = c.limits();
  const uint32_t maxDim = cube ? lim.maxImageDimensionCube : lim.maxImageDimension2D;
  if (sw > maxDim || sh > maxDim)
    throw InputError("", "envmap", "the map is larger than " + c.caps().name + " allows");
  // Linear filtering of R32G32B32A32_SFLOAT is optional (spec "Required Format Support"), and
  // so are its blits (VUID-vkCmdBlitImage-srcImage-01999, -02001): say so instead of failing
  // validation.
  VkFormatProperties fp{};
  vkGetPhysicalDeviceFormatProperties(c.physicalDevice(), kEnvFormat, &fp);
  VkFormatFeatureFlags need =
      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  const uint32_t levels = mipChain ? mipLevelCount(sw, sh) : 1u;
  if (levels > 1) need |= VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
  if ((fp.optimalTilingFeatures & need) != need)
    throw DeviceError("environment maps need R32G32B32A32_SFLOAT images with linear filtering" +
                      std::string(levels > 1 ? " and blits" : "") + ", which " + c.caps().name +
                      " does not support");

  GpuEnvironment out;
  out.type = in.type;
  out.levels = levels;
  out.image = createLayered(
      c, sw, sh, layers, cube,
      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
          (levels > 1 ? VkImageUsageFlags{VK_IMAGE_USAGE_TRANSFER_SRC_BIT} : VkImageUsageFlags{0}),
      name, levels);
  if (cube) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = out.image.image.get();
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vi.format = kEnvFormat;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels, 0, 6};
    VkImageView raw = VK_NULL_HANDLE;
    MOIRE_VK_CHECK(vkCreateImageView(c.device(), &vi, nullptr, &raw));
    out.faces = OwnedImageView(c.device(), raw);
    c.name(VK_OBJECT_TYPE_IMAGE_VIEW, raw, name + " faces view");
  }
  const VkDeviceSize face = VkDeviceSize{16} * sw * sh;
  staging.push_back(
      createBuffer(c, face * layers, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, name + " upload"));
  const Buffer& upload = staging.back();
  for (uint32_t l = 0; l < layers; ++l)
    std::memcpy(static_cast<char*>(upload.mapped) + l * face, in.faces[l].pixels.data(), face);

  constexpr VkPipelineStageFlags2 kCopy = VK_PIPELINE_STAGE_2_COPY_BIT;
  constexpr VkPipelineStageFlags2 kBlit = VK_PIPELINE_STAGE_2_BLIT_BIT;
  VkImage im = out.image.image.get();
  // Every level to TRANSFER_DST: level 0 for the copy, the others for the blits; UNDEFINED
  // discards (the image is new).
  layersBarrier(cmd, im, kCopy, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, kCopy | kBlit,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  VkBufferImageCopy up{};
  up.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers};
  up.imageExtent = {sw, sh, 1};
  vkCmdCopyBufferToImage(cmd, upload.buffer.get(), im, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &up);
  recordBlitChain(cmd, im, sw, sh, layers, levels, dstStage);
  return out;
}

}  // namespace moire::gpu
