#pragma once
// Mip generation by a compute shader (render.texture.mip_generation = compute): every level of an
// RGBA8 texture is computed in one storage buffer by shaders/mip_downsample.comp, one dispatch per
// level from the previous level, then copied into the image. The filters (box, Lanczos-3) are
// described in src/ref/mip.hpp, whose CPU versions the parity tests compare against.
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/texture_settings.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

class MipCompute {
 public:
  MipCompute(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  // Records: `img`'s texels into a host-visible storage buffer (appended to `staging`), the
  // dispatches for levels 1..out.levels-1 and the copy of every level into `out`, whose levels
  // must all be in TRANSFER_DST_OPTIMAL and stay there.
  void record(VkCommandBuffer cmd, const Image& img, bool srgb, MipFilter filter, GpuImage& out,
              std::vector<Buffer>& staging, const std::string& name);
  // Frees the descriptor pools of recorded uploads; call once their submission has completed.
  void releaseRecorded() { pools_.clear(); }

 private:
  VkContext& ctx_;
  OwnedSetLayout setLayout_;
  OwnedPipelineLayout layout_;
  OwnedShaderModule module_;
  OwnedPipeline pipeline_;
  std::vector<OwnedDescriptorPool> pools_;
};

}  // namespace moire::gpu
