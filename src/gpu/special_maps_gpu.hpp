#pragma once
// The GPU side of the special texture maps (docs/techniques/special-maps.md): a real
// VK_IMAGE_TYPE_1D image for the 1D modes (all mip levels uploaded from core bakeTexture1D) and
// a VK_IMAGE_TYPE_3D image for the wood volume (core bakeWoodVolume), both R8G8B8A8_UNORM, at
// MOIRE_BINDING_TEX1D / MOIRE_BINDING_TEX3D of the material set.
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/special_maps.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

struct SpecialTextures {
  GpuImage tex1d;
  OwnedSampler sampler1d;
  GpuImage tex3d;
  OwnedSampler sampler3d;
};

// Records the upload of the special block's textures; a mode that uses only one of them gets a
// one-texel image for the other (the material set's bindings always need a valid descriptor).
// `p.mode == None` gives the two one-texel images (the draws without special maps). The images
// end in SHADER_READ_ONLY_OPTIMAL, visible to the vertex (pre-classification) and fragment
// stages. Staging buffers are appended to `staging`.
SpecialTextures recordSpecialUpload(VkContext& ctx, VkCommandBuffer cmd, const SpecialMaps& p,
                                    std::vector<Buffer>& staging, const std::string& name);

}  // namespace moire::gpu
