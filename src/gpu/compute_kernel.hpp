#pragma once
// One compute shader with its own set layout, pipeline layout, pipeline and descriptor pool: the
// image-based-lighting bake's passes (gpu/ibl_gpu.cpp) are a handful of these, each bound with a
// set made for the dispatch. The pool is reset as a whole (resetSets) once the submission that
// used its sets has finished.
#include <string>
#include <utility>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// One descriptor of a set: an image (sampler null for a storage image) or a buffer.
struct KernelBinding {
  uint32_t binding = 0;
  VkDescriptorImageInfo image{};
  VkDescriptorBufferInfo buffer{};
};

class ComputeKernel {
 public:
  // `bindings`: (binding number, descriptor type), one descriptor each; `pushSize` bytes of push
  // constants. Compiles `shader` (a file of shaderDir) through the SPIR-V cache.
  ComputeKernel(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir,
                const std::string& shader,
                std::vector<std::pair<uint32_t, VkDescriptorType>> bindings, uint32_t pushSize);

  // A set from the kernel's pool with these descriptors written (every binding of the layout).
  VkDescriptorSet makeSet(const std::vector<KernelBinding>& descriptors);
  // Binds the pipeline and `set`, pushes `push` (pushSize bytes) and dispatches.
  void record(VkCommandBuffer cmd, VkDescriptorSet set, const void* push, uint32_t x, uint32_t y,
              uint32_t z) const;
  // Frees every set made so far (none may be in use by the device).
  void resetSets();

 private:
  VkContext& ctx_;
  std::vector<std::pair<uint32_t, VkDescriptorType>> bindings_;
  uint32_t pushSize_;
  std::string name_;
  OwnedSetLayout setLayout_;
  OwnedPipelineLayout layout_;
  OwnedShaderModule module_;
  OwnedPipeline pipeline_;
  OwnedDescriptorPool pool_;
};

}  // namespace moire::gpu
