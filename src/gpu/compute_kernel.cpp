#include "gpu/compute_kernel.hpp"

#include "gpu/shader_compiler.hpp"
#include "gpu/shader_module.hpp"
#include "gpu/vk_check.hpp"

namespace moire::gpu {

namespace {
// Sets one pool holds before resetSets: a bake makes one per dispatch (a specular chain of a
// 2048 cube has 10 levels, the other passes one each).
constexpr uint32_t kSetsPerPool = 64;
}  // namespace

ComputeKernel::ComputeKernel(VkContext& ctx, const std::string& shaderDir,
                             const std::string& cacheDir, const std::string& shader,
                             std::vector<std::pair<uint32_t, VkDescriptorType>> bindings,
                             uint32_t pushSize)
    : ctx_(ctx), bindings_(std::move(bindings)), pushSize_(pushSize), name_(shader) {
  PassLayout pl = createPassLayout(ctx, bindings_, pushSize, shader);
  setLayout_ = std::move(pl.set);
  layout_ = std::move(pl.layout);
  module_ = loadShaderModule(ctx, shaderDir, cacheDir, shader, ShaderStage::Compute);
  pipeline_ = createComputePipeline(ctx, layout_.get(), module_.get(), shader);

  std::vector<VkDescriptorPoolSize> sizes;
  for (const auto& [binding, type] : bindings_) sizes.push_back({type, kSetsPerPool});
  VkDescriptorPoolCreateInfo pci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pci.maxSets = kSetsPerPool;
  pci.poolSizeCount = static_cast<uint32_t>(sizes.size());
  pci.pPoolSizes = sizes.data();
  VkDescriptorPool rawPool = VK_NULL_HANDLE;
  MOIRE_VK_CHECK(vkCreateDescriptorPool(ctx.device(), &pci, nullptr, &rawPool));
  pool_ = OwnedDescriptorPool(ctx.device(), rawPool);
}

VkDescriptorSet ComputeKernel::makeSet(const std::vector<KernelBinding>& descriptors) {
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkDescriptorSetLayout sl = setLayout_.get();
  VkDescriptorSetAllocateInfo dai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dai.descriptorPool = pool_.get();
  dai.descriptorSetCount = 1;
  dai.pSetLayouts = &sl;
  MOIRE_VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &dai, &set));
  std::vector<VkWriteDescriptorSet> writes;
  for (const KernelBinding& d : descriptors) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = d.binding;
    w.descriptorCount = 1;
    for (const auto& [binding, type] : bindings_)
      if (binding == d.binding) w.descriptorType = type;
    if (w.descriptorType == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER ||
        w.descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER)
      w.pBufferInfo = &d.buffer;
    else
      w.pImageInfo = &d.image;
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(ctx_.device(), static_cast<uint32_t>(writes.size()), writes.data(), 0,
                         nullptr);
  return set;
}

void ComputeKernel::record(VkCommandBuffer cmd, VkDescriptorSet set, const void* push, uint32_t x,
                           uint32_t y, uint32_t z) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_.get(), 0, 1, &set, 0,
                          nullptr);
  if (pushSize_ > 0)
    vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, pushSize_, push);
  vkCmdDispatch(cmd, x, y, z);
}

void ComputeKernel::resetSets() {
  MOIRE_VK_CHECK(vkResetDescriptorPool(ctx_.device(), pool_.get(), 0));
}

}  // namespace moire::gpu
