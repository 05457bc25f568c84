#include "gpu/special_maps_gpu.hpp"

#include <algorithm>
#include <cstring>

namespace moire::gpu {

namespace {

// An optimal-tiling R8G8B8A8_UNORM image of the given type (1D: height = depth = 1; 3D: one
// level) with a view of all its levels. UNORM, not sRGB: the baked values are linear.
GpuImage createTypedImage(VkContext& ctx, VkImageType type, uint32_t w, uint32_t h, uint32_t d,
                          uint32_t levels, const std::string& name) {
  ImageDesc desc;
  desc.width = w;
  desc.height = h;
  desc.depth = d;
  desc.levels = levels;
  desc.format = VK_FORMAT_R8G8B8A8_UNORM;
  desc.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  desc.imageType = type;
  desc.viewType = type == VK_IMAGE_TYPE_1D ? VK_IMAGE_VIEW_TYPE_1D : VK_IMAGE_VIEW_TYPE_3D;
  return createImage(ctx, desc, name);
}

// Copies `levels` (each level's bytes, tightly packed) into `img` and moves every level to
// SHADER_READ_ONLY_OPTIMAL for the vertex and fragment stages.
void upload(VkContext& ctx, VkCommandBuffer cmd, const GpuImage& img,
            const std::vector<std::vector<uint8_t>>& levels, uint32_t depth,
            std::vector<Buffer>& staging, const std::string& name) {
  size_t total = 0;
  for (const auto& l : levels) total += l.size();
  Buffer& stage = staging.emplace_back(
      createBuffer(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true, name + " staging"));
  std::vector<VkBufferImageCopy> copies;
  size_t offset = 0;
  for (uint32_t i = 0; i < levels.size(); ++i) {
    std::memcpy(static_cast<uint8_t*>(stage.mapped) + offset, levels[i].data(), levels[i].size());
    VkBufferImageCopy c{};
    c.bufferOffset = offset;  // a multiple of 4 (texel size): VUID-VkBufferImageCopy-bufferOffset
    c.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    c.imageExtent = {std::max(1u, img.width >> i), std::max(1u, img.height >> i),
                     std::max(1u, depth >> i)};
    copies.push_back(c);
    offset += levels[i].size();
  }
  barrier(cmd, {img.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, img.levels, VK_PIPELINE_STAGE_2_NONE,
                VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL});
  vkCmdCopyBufferToImage(cmd, stage.buffer.get(), img.image.get(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, static_cast<uint32_t>(copies.size()),
                         copies.data());
  barrier(cmd,
          {img.image.get(), VK_IMAGE_ASPECT_COLOR_BIT, 0, img.levels, VK_PIPELINE_STAGE_2_COPY_BIT,
           VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
           VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
           VK_ACCESS_2_SHADER_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
}

}  // namespace

SpecialTextures recordSpecialUpload(VkContext& ctx, VkCommandBuffer cmd, const SpecialMaps& p,
                                    std::vector<Buffer>& staging, const std::string& name) {
  SpecialTextures out;
  const std::vector<uint8_t> white{255, 255, 255, 255};
  if (usesTexture1D(p.mode)) {
    const std::vector<Texture1DLevel> levels = bakeTexture1D(p);
    std::vector<std::vector<uint8_t>> bytes;
    for (const Texture1DLevel& l : levels) bytes.push_back(l.bytes);
    out.tex1d = createTypedImage(ctx, VK_IMAGE_TYPE_1D, static_cast<uint32_t>(p.size), 1, 1,
                                 static_cast<uint32_t>(levels.size()), name + " 1D texture");
    upload(ctx, cmd, out.tex1d, bytes, 1, staging, name + " 1D texture");
    out.sampler1d = createSampler(ctx, texture1DSampler(p, static_cast<int>(levels.size())),
                                  name + " 1D sampler");
  } else {
    out.tex1d = createTypedImage(ctx, VK_IMAGE_TYPE_1D, 1, 1, 1, 1, name + " dummy 1D texture");
    upload(ctx, cmd, out.tex1d, {white}, 1, staging, name + " dummy 1D texture");
    out.sampler1d = createSampler(ctx, texture1DSampler(p, 1), name + " dummy 1D sampler");
  }
  // The volume: one level, LINEAR in three dimensions, CLAMP_TO_EDGE (ref::sampleVolume).
  SamplerDesc s3;
  s3.addressModeU = s3.addressModeV = s3.addressModeW = AddressMode::ClampToEdge;
  s3.maxLod = 0.0f;
  if (usesTexture3D(p.mode)) {
    const auto n = static_cast<uint32_t>(p.size);
    out.tex3d = createTypedImage(ctx, VK_IMAGE_TYPE_3D, n, n, n, 1, name + " 3D texture");
    upload(ctx, cmd, out.tex3d, {bakeWoodVolume(p)}, n, staging, name + " 3D texture");
  } else {
    out.tex3d = createTypedImage(ctx, VK_IMAGE_TYPE_3D, 1, 1, 1, 1, name + " dummy 3D texture");
    upload(ctx, cmd, out.tex3d, {white}, 1, staging, name + " dummy 3D texture");
  }
  out.sampler3d = createSampler(ctx, s3, name + " 3D sampler");
  return out;
}

}  // namespace moire::gpu
