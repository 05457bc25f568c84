#pragma once
// Light maps on the GPU path (docs/techniques/light-maps.md): the float texture and its sampler,
// bound at MOIRE_BINDING_LIGHTMAP of the material set; shaders/include/lightmap.glsl samples it.
#include <string>
#include <vector>

#include "core/image.hpp"
#include "gpu/resources.hpp"

namespace moire::gpu {

// Light maps are linear float RGBA: VK_FORMAT_R32G32B32A32_SFLOAT, one level (a light map is
// seen at roughly its own resolution; no mip chain), final layout SHADER_READ_ONLY_OPTIMAL.
// Linear filtering of this format is optional (spec "Required Format Support"): throws
// DeviceError naming the device when it is missing. The staging buffer is appended to `staging`.
GpuImage recordLightmapUpload(VkContext& ctx, VkCommandBuffer cmd, const ImageF& img,
                              std::vector<Buffer>& staging, const std::string& name);

// Bilinear, CLAMP_TO_EDGE in u and v, level 0 only (mipmapMode NEAREST, maxLod 0): what
// src/ref/lightmap.cpp sampleLightmap models.
OwnedSampler createLightmapSampler(VkContext& ctx, const std::string& name);

}  // namespace moire::gpu
