#pragma once
// The image-based-lighting bake recorded on a device (docs/techniques/image-based-lighting.md):
// the renderer keeps its result on the device, GpuIblBaker reads it back. Vulkan stays inside
// src/gpu.
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/ibl.hpp"
#include "gpu/compute_kernel.hpp"
#include "gpu/env_images.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// A bake's images, every level SHADER_READ_ONLY_OPTIMAL once the recorded commands ran. The cubes
// have CUBE views (`image.view`) and 2D-array views of all their levels (`faces`).
struct GpuIblImages {
  GpuImage source, irradiance, specular, lut;
  OwnedImageView sourceFaces, irradianceFaces, specularFaces;
  Buffer sh;  // 9 vec4 (rgb = L_lm), host visible
  uint32_t sourceLevels = 1, specularLevels = 1;
  std::vector<OwnedImageView> storageViews;  // per-level storage views the dispatches wrote
  GpuEnvironment input;  // the uploaded map the source was converted from (free after the bake)
};

class IblBake {
 public:
  IblBake(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  ~IblBake();

  // Records the whole bake of `env` into `cmd`; images end visible to `dstStage`. The staging
  // buffers go to `staging` (they must outlive the submission). Call resetSets after the
  // submission has finished. Throws InputError for a malformed map or settings.
  GpuIblImages record(VkCommandBuffer cmd, const EnvMap& env, const IblSettings& s,
                      VkPipelineStageFlags2 dstStage, std::vector<Buffer>& staging);
  void resetSets();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire::gpu
