#include "gpu/resources.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>

#include "gpu/mip_compute.hpp"

namespace moire::gpu {

Buffer createBuffer(VkContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible,
                    const std::string& name) {
  Buffer b;
  b.size = std::max<VkDeviceSize>(size, 16);
  VkBufferCreateInfo ci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  ci.size = b.size;
  ci.usage = usage;
  ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateBuffer(ctx.device(), &ci, nullptr, &raw));
  b.buffer = OwnedBuffer(ctx.device(), raw);
  ctx.name(VK_OBJECT_TYPE_BUFFER, raw, name);

  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(ctx.device(), raw, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex =
      hostVisible ? ctx.memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                                                           VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)
                  : ctx.memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory mem = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(allocateTracked(ctx.device(), ai, &mem));
  b.memory = OwnedMemory(ctx.device(), mem);
  ctx.name(VK_OBJECT_TYPE_DEVICE_MEMORY, mem, name + " memory");
  MOIRE_VK_CHECK(vkBindBufferMemory(ctx.device(), raw, mem, 0));
  // vkFreeMemory unmaps implicitly (spec 11.2.10 "Freeing Device Memory"), so no unmap owner.
  if (hostVisible) MOIRE_VK_CHECK(vkMapMemory(ctx.device(), mem, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

GpuImage createImage(VkContext& ctx, const ImageDesc& d, const std::string& name) {
  GpuImage img;
  img.format = d.format;
  img.width = d.width;
  img.height = d.height;
  img.levels = d.levels;
  img.samples = d.samples;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.flags = d.flags;
  ci.imageType = d.imageType;
  ci.format = d.format;
  ci.extent = {d.width, d.height, d.depth};
  ci.mipLevels = d.levels;
  ci.arrayLayers = d.layers;
  ci.samples = d.samples;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = d.usage;
  ci.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImage raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateImage(ctx.device(), &ci, nullptr, &raw));
  img.image = OwnedImage(ctx.device(), raw);
  ctx.name(VK_OBJECT_TYPE_IMAGE, raw, name);

  VkMemoryRequirements req{};
  vkGetImageMemoryRequirements(ctx.device(), raw, &req);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = ctx.memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  VkDeviceMemory mem = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(allocateTracked(ctx.device(), ai, &mem));
  img.memory = OwnedMemory(ctx.device(), mem);
  ctx.name(VK_OBJECT_TYPE_DEVICE_MEMORY, mem, name + " memory");
  MOIRE_VK_CHECK(vkBindImageMemory(ctx.device(), raw, mem, 0));

  VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vi.image = raw;
  vi.viewType = d.viewType;
  vi.format = d.format;
  vi.subresourceRange = {d.aspect, 0, d.levels, 0, d.layers};
  VkImageView view = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateImageView(ctx.device(), &vi, nullptr, &view));
  img.view = OwnedImageView(ctx.device(), view);
  ctx.name(VK_OBJECT_TYPE_IMAGE_VIEW, view, name + " view");
  return img;
}

OwnedPipeline createComputePipeline(VkContext& ctx, VkPipelineLayout layout, VkShaderModule module,
                                    const std::string& name) {
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  ci.stage.module = module;
  ci.stage.pName = "main";
  ci.layout = layout;
  VkPipeline raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(
      vkCreateComputePipelines(ctx.device(), ctx.pipelineCache(), 1, &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_PIPELINE, raw, name);
  return OwnedPipeline(ctx.device(), raw);
}

PassLayout createPassLayout(VkContext& ctx,
                            const std::vector<std::pair<uint32_t, VkDescriptorType>>& bindings,
                            uint32_t pushSize, const std::string& name, VkShaderStageFlags stages) {
  std::vector<VkDescriptorSetLayoutBinding> b(bindings.size());
  for (size_t i = 0; i < bindings.size(); ++i) {
    b[i].binding = bindings[i].first;
    b[i].descriptorType = bindings[i].second;
    b[i].descriptorCount = 1;
    b[i].stageFlags = stages;
  }
  VkDescriptorSetLayoutCreateInfo sci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  sci.bindingCount = static_cast<uint32_t>(b.size());
  sci.pBindings = b.data();
  VkDescriptorSetLayout rawSet = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &sci, nullptr, &rawSet));
  PassLayout out;
  out.set = OwnedSetLayout(ctx.device(), rawSet);
  ctx.name(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, rawSet, name + " set");

  const VkPushConstantRange pcr{stages, 0, pushSize};
  VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  lci.setLayoutCount = 1;
  lci.pSetLayouts = &rawSet;
  lci.pushConstantRangeCount = pushSize ? 1 : 0;
  lci.pPushConstantRanges = &pcr;
  VkPipelineLayout rawLayout = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreatePipelineLayout(ctx.device(), &lci, nullptr, &rawLayout));
  out.layout = OwnedPipelineLayout(ctx.device(), rawLayout);
  ctx.name(VK_OBJECT_TYPE_PIPELINE_LAYOUT, rawLayout, name + " layout");
  return out;
}

void barrier(VkCommandBuffer cmd, const ImageBarrier& b) {
  VkImageMemoryBarrier2 ib{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  ib.srcStageMask = b.srcStage;
  ib.srcAccessMask = b.srcAccess;
  ib.dstStageMask = b.dstStage;
  ib.dstAccessMask = b.dstAccess;
  ib.oldLayout = b.oldLayout;
  ib.newLayout = b.newLayout;
  ib.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  ib.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  ib.image = b.image;
  ib.subresourceRange = {b.aspect, b.baseLevel, b.levelCount, 0, b.layerCount};
  // MOIRE_FAULT=sync_hazard: the barriers still change layouts but wait for nothing, a hazard
  // only synchronization validation sees; proves `tools/dev test-sync` really enables it.
  static const bool hazard = [] {
    const char* f = std::getenv("MOIRE_FAULT");
    return f && std::string(f) == "sync_hazard";
  }();
  if (hazard) {
    ib.srcStageMask = VK_PIPELINE_STAGE_2_NONE;
    ib.srcAccessMask = VK_ACCESS_2_NONE;
  }
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = 1;
  di.pImageMemoryBarriers = &ib;
  vkCmdPipelineBarrier2(cmd, &di);
}

void bufferBarrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags2 srcStage,
                   VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                   VkAccessFlags2 dstAccess) {
  VkBufferMemoryBarrier2 bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
  bb.srcStageMask = srcStage;
  bb.srcAccessMask = srcAccess;
  bb.dstStageMask = dstStage;
  bb.dstAccessMask = dstAccess;
  bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.buffer = buffer;
  bb.offset = 0;
  bb.size = VK_WHOLE_SIZE;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.bufferMemoryBarrierCount = 1;
  di.pBufferMemoryBarriers = &bb;
  vkCmdPipelineBarrier2(cmd, &di);
}

void transferToHostBarrier(VkCommandBuffer cmd, VkBuffer buffer) {
  // Device writes become visible to host reads only through a HOST-stage barrier followed by the
  // fence wait (spec 7.1.3 "Availability, Visibility"; 7.9 "Host Write Ordering Guarantees").
  bufferBarrier(cmd, buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

void recordCopyImage(VkCommandBuffer cmd, VkImage src, VkFormat srcFormat, const GpuImage& dst,
                     uint32_t w, uint32_t h) {
  constexpr VkImageSubresourceLayers kLevel0 = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  if (srcFormat == dst.format) {
    VkImageCopy c{};
    c.srcSubresource = kLevel0;
    c.dstSubresource = kLevel0;
    c.extent = {w, h, 1};
    vkCmdCopyImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.image.get(),
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &c);
    return;
  }
  VkImageBlit b{};
  b.srcSubresource = kLevel0;
  b.dstSubresource = kLevel0;
  b.srcOffsets[1] = {static_cast<int32_t>(w), static_cast<int32_t>(h), 1};
  b.dstOffsets[1] = b.srcOffsets[1];
  vkCmdBlitImage(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.image.get(),
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &b, VK_FILTER_NEAREST);
}

uint32_t mipLevelCount(uint32_t w, uint32_t h) {
  uint32_t n = 1;
  for (uint32_t m = std::max(w, h); m > 1; m >>= 1) ++n;
  return n;
}

VkFormat textureFormat(bool srgb) {
  return srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
}

GpuImage recordTextureUpload(VkContext& ctx, VkCommandBuffer cmd, const Image& img, bool srgb,
                             VkImageLayout finalLayout, std::vector<Buffer>& staging,
                             const std::string& name, MipCompute* compute, MipFilter filter) {
  if (img.format == PixelFormat::RGBA32_SFLOAT)
    throw InputError(img.name, "image",
                     "a float image cannot be a base colour texture (textures are RGBA8)");
  if (img.width <= 0 || img.height <= 0 ||
      img.data.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height) * 4)
    throw InputError(img.name, "image",
                     "RGBA8 image of " + std::to_string(img.width) + "x" +
                         std::to_string(img.height) + " has " + std::to_string(img.data.size()) +
                         " bytes");
  const auto w = static_cast<uint32_t>(img.width), h = static_cast<uint32_t>(img.height);
  if (w > ctx.limits().maxImageDimension2D || h > ctx.limits().maxImageDimension2D)
    throw InputError(img.name, "image",
                     std::to_string(w) + "x" + std::to_string(h) +
                         " exceeds the device's maxImageDimension2D of " +
                         std::to_string(ctx.limits().maxImageDimension2D));

  const VkFormat format = textureFormat(srgb);
  // vkCmdBlitImage needs BLIT_SRC/BLIT_DST (VUID-vkCmdBlitImage-srcImage-01999, -dstImage-02000)
  // and, for VK_FILTER_LINEAR, SAMPLED_IMAGE_FILTER_LINEAR (VUID-vkCmdBlitImage-filter-02001).
  VkFormatProperties fp{};
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format, &fp);
  const VkFormatFeatureFlags need =
      VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
      VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
      VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if ((fp.optimalTilingFeatures & need) != need)
    throw DeviceError(std::string("the device cannot generate mipmaps for ") +
                      (srgb ? "R8G8B8A8_SRGB" : "R8G8B8A8_UNORM") +
                      " textures (needs blit src/dst and linear filtering)");

  ImageDesc d;
  d.width = w;
  d.height = h;
  d.levels = mipLevelCount(w, h);
  d.format = format;
  d.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
            VK_IMAGE_USAGE_SAMPLED_BIT;
  GpuImage out = createImage(ctx, d, name);
  const bool forShader = finalLayout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const VkPipelineStageFlags2 dstStage =
      forShader ? VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT : VK_PIPELINE_STAGE_2_COPY_BIT;
  const VkAccessFlags2 dstAccess =
      forShader ? VK_ACCESS_2_SHADER_READ_BIT : VK_ACCESS_2_TRANSFER_READ_BIT;

  if (compute) {
    // Every level is written by one buffer-to-image copy after the compute dispatches.
    barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels, VK_PIPELINE_STAGE_2_NONE,
                  VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
    ctx.passBegin(cmd, "mip generation");  // the compute path uploads every level itself
    compute->record(cmd, img, srgb, filter, out, staging, name);
    ctx.passEnd(cmd, "mip generation");
    barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels,
                  VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, dstStage, dstAccess, finalLayout});
    return out;
  }

  Buffer& stage = staging.emplace_back(createBuffer(
      ctx, img.data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, name + " staging"));
  std::memcpy(stage.mapped, img.data.data(), img.data.size());

  // Every level to TRANSFER_DST; level 0 receives the texels, level i the blit of level i-1.
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels, VK_PIPELINE_STAGE_2_NONE,
                VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {w, h, 1};
  ctx.passBegin(cmd, "texture upload");
  vkCmdCopyBufferToImage(cmd, stage.buffer.get(), out.image.get(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  ctx.passEnd(cmd, "texture upload");
  ctx.passBegin(cmd, "mip generation");

  // gpu/mip_disk_cache stores this chain's output: bump its kVersion when the chain changes.
  // Level sizes max(1, floor(n / 2^i)) (spec 12.3.3). The blit filters the source at the
  // destination texel centres scaled to the source (spec 20.5 "Image Copies with Scaling"):
  // exact 2:1 is a 2x2 box; sRGB images are filtered in linear and re-encoded.
  for (uint32_t i = 1; i < d.levels; ++i) {
    barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, i - 1, 1,
                  VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT,
                  VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    const auto sw = static_cast<int32_t>(std::max(1u, w >> (i - 1)));
    const auto sh = static_cast<int32_t>(std::max(1u, h >> (i - 1)));
    const auto dw = static_cast<int32_t>(std::max(1u, w >> i));
    const auto dh = static_cast<int32_t>(std::max(1u, h >> i));
    VkImageBlit2 region{VK_STRUCTURE_TYPE_IMAGE_BLIT_2};
    region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i - 1, 0, 1};
    region.srcOffsets[1] = {sw, sh, 1};
    region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    region.dstOffsets[1] = {dw, dh, 1};
    VkBlitImageInfo2 bi{VK_STRUCTURE_TYPE_BLIT_IMAGE_INFO_2};
    bi.srcImage = out.image.get();
    bi.srcImageLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    bi.dstImage = out.image.get();
    bi.dstImageLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    bi.regionCount = 1;
    bi.pRegions = &region;
    bi.filter = VK_FILTER_LINEAR;
    vkCmdBlitImage2(cmd, &bi);
  }
  ctx.passEnd(cmd, "mip generation");

  if (d.levels > 1)
    barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, d.levels - 1,
                  VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dstStage, dstAccess, finalLayout});
  barrier(cmd, {out.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, d.levels - 1, 1,
                VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, dstStage, dstAccess, finalLayout});
  return out;
}

namespace {
VkFilter vkFilter(Filter f) {
  return f == Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
}
VkSamplerMipmapMode vkMip(MipmapMode m) {
  return m == MipmapMode::Nearest ? VK_SAMPLER_MIPMAP_MODE_NEAREST : VK_SAMPLER_MIPMAP_MODE_LINEAR;
}
VkSamplerAddressMode vkAddress(AddressMode a) {
  switch (a) {
    case AddressMode::Repeat:
      return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    case AddressMode::MirroredRepeat:
      return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case AddressMode::ClampToEdge:
      return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    case AddressMode::ClampToBorder:
      return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    case AddressMode::MirrorClampToEdge:
      return VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE;
  }
  return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}
VkBorderColor vkBorder(BorderColor b) {
  switch (b) {
    case BorderColor::TransparentBlack:
      return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    case BorderColor::OpaqueBlack:
      return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
    case BorderColor::OpaqueWhite:
      return VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  }
  return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
}
}  // namespace

OwnedSampler createSampler(VkContext& ctx, const SamplerDesc& d, const std::string& name) {
  // mesh.frag samples with implicit LOD, which unnormalized coordinates forbid
  // (VUID-vkCmdDraw-None-08609 family; spec 16.2 "Samplers", unnormalizedCoordinates).
  if (d.unnormalizedCoordinates)
    throw InputError("", "sampler.unnormalizedCoordinates",
                     "unnormalized texture coordinates are not supported for material textures");
  for (AddressMode a : {d.addressModeU, d.addressModeV, d.addressModeW})
    if (a == AddressMode::MirrorClampToEdge && !ctx.mirrorClampToEdgeEnabled())
      throw InputError("", "sampler.wrap",
                       "mirror_clamp_to_edge needs samplerMirrorClampToEdge, which " +
                           ctx.caps().name + " lacks");
  VkSamplerCreateInfo ci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  ci.magFilter = vkFilter(d.magFilter);
  ci.minFilter = vkFilter(d.minFilter);
  ci.mipmapMode = vkMip(d.mipmapMode);
  ci.addressModeU = vkAddress(d.addressModeU);
  ci.addressModeV = vkAddress(d.addressModeV);
  ci.addressModeW = vkAddress(d.addressModeW);
  ci.mipLodBias = d.mipLodBias;
  // VUID-VkSamplerCreateInfo-anisotropyEnable-01070: only with the samplerAnisotropy feature;
  // VUID-VkSamplerCreateInfo-anisotropyEnable-01071: maxAnisotropy in [1, the device limit].
  ci.anisotropyEnable = (d.anisotropyEnable && ctx.anisotropyEnabled()) ? VK_TRUE : VK_FALSE;
  ci.maxAnisotropy = ci.anisotropyEnable
                         ? std::clamp(d.maxAnisotropy, 1.0f, ctx.limits().maxSamplerAnisotropy)
                         : std::max(1.0f, d.maxAnisotropy);
  ci.compareEnable = VK_FALSE;
  ci.compareOp = VK_COMPARE_OP_ALWAYS;
  ci.minLod = d.minLod;
  ci.maxLod = d.maxLod;  // kLodClampNone == VK_LOD_CLAMP_NONE (1000.0f)
  ci.borderColor = vkBorder(d.borderColor);
  ci.unnormalizedCoordinates = VK_FALSE;
  VkSampler raw = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateSampler(ctx.device(), &ci, nullptr, &raw));
  ctx.name(VK_OBJECT_TYPE_SAMPLER, raw, name);
  return OwnedSampler(ctx.device(), raw);
}

}  // namespace moire::gpu
