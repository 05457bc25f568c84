#include "gpu/mip_compute.hpp"
#include "gpu/shader_module.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "gpu/shader_compiler.hpp"
#include "mip.h"

namespace fs = std::filesystem;

namespace moire::gpu {

using mip::MipPush;
static_assert(sizeof(MipPush) == 32, "MipPush must match its std430 push constant layout");

MipCompute::MipCompute(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir)
    : ctx_(ctx) {
  PassLayout cl =
      createPassLayout(ctx, {{MOIRE_MIP_BINDING_TEXELS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
                       sizeof(MipPush), "mip compute");
  setLayout_ = std::move(cl.set);
  layout_ = std::move(cl.layout);

  module_ = loadShaderModule(ctx, shaderDir, cacheDir, "mip_downsample.comp", ShaderStage::Compute);

  VkComputePipelineCreateInfo pci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pci.stage.module = module_.get();
  pci.stage.pName = "main";
  pci.layout = layout_.get();
  VkPipeline rawPipeline = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(
      vkCreateComputePipelines(ctx.device(), ctx.pipelineCache(), 1, &pci, nullptr, &rawPipeline));
  ctx.name(VK_OBJECT_TYPE_PIPELINE, rawPipeline, "mip downsample");
  pipeline_ = OwnedPipeline(ctx.device(), rawPipeline);
}

void MipCompute::record(VkCommandBuffer cmd, const Image& img, bool srgb, MipFilter filter,
                        GpuImage& out, std::vector<Buffer>& staging, const std::string& name) {
  // Level i is max(1, floor(n / 2^i)) (spec 12.3.3 "Image Miplevel Sizing"); level i starts
  // after the texels of levels 0..i-1.
  std::vector<uint32_t> w(out.levels), h(out.levels), offset(out.levels);
  uint32_t total = 0;
  for (uint32_t i = 0; i < out.levels; ++i) {
    w[i] = std::max(1u, out.width >> i);
    h[i] = std::max(1u, out.height >> i);
    offset[i] = total;
    total += w[i] * h[i];
  }
  Buffer& buf = staging.emplace_back(
      createBuffer(ctx_, VkDeviceSize{4} * total,
                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true,
                   name + " mip texels"));
  std::memcpy(buf.mapped, img.data.data(),
              std::min<size_t>(img.data.size(), size_t{4} * w[0] * h[0]));

  VkDevice dev = ctx_.device();
  const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.maxSets = 1;
  pci.poolSizeCount = 1;
  pci.pPoolSizes = &size;
  VkDescriptorPool rawPool = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorPool(dev, &pci, nullptr, &rawPool));
  pools_.emplace_back(dev, rawPool);
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkDescriptorSetLayout sl = setLayout_.get();
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = rawPool;
  dai.descriptorSetCount = 1;
  dai.pSetLayouts = &sl;
  MOIRE_VK_CHECK(vkAllocateDescriptorSets(dev, &dai, &set));
  const VkDescriptorBufferInfo bi{buf.buffer.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet wr{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  wr.dstSet = set;
  wr.dstBinding = MOIRE_MIP_BINDING_TEXELS;
  wr.descriptorCount = 1;
  wr.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  wr.pBufferInfo = &bi;
  vkUpdateDescriptorSets(dev, 1, &wr, 0, nullptr);

  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set, 0,
                          nullptr);
  for (uint32_t i = 1; i < out.levels; ++i) {
    MipPush p{};
    p.size = glm::ivec4(w[i - 1], h[i - 1], w[i], h[i]);
    p.params =
        glm::ivec4(offset[i - 1], offset[i],
                   filter == MipFilter::Lanczos ? MOIRE_MIP_FILTER_LANCZOS : MOIRE_MIP_FILTER_BOX,
                   srgb ? 1 : 0);
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof p, &p);
    vkCmdDispatch(cmd, (w[i] + MOIRE_MIP_GROUP - 1) / MOIRE_MIP_GROUP,
                  (h[i] + MOIRE_MIP_GROUP - 1) / MOIRE_MIP_GROUP, 1);
    // Level i is read by the next dispatch (or the copy below).
    bufferBarrier(cmd, buf.buffer.get(), VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  }
  std::vector<VkBufferImageCopy> copies(out.levels);
  for (uint32_t i = 0; i < out.levels; ++i) {
    copies[i].bufferOffset = VkDeviceSize{4} * offset[i];
    copies[i].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, i, 0, 1};
    copies[i].imageExtent = {w[i], h[i], 1};
  }
  vkCmdCopyBufferToImage(cmd, buf.buffer.get(), out.image.get(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, out.levels, copies.data());
}

}  // namespace moire::gpu
