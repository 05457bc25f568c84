#pragma once
// Environment-map images on the GPU (docs/techniques/environment-maps.md), shared by the converter
// (gpu/envmap_gpu.cpp) and the renderer's reflective materials and background
// (gpu/gpu_renderer.cpp): layered RGBA32F images (a cube-compatible one for cube maps), barriers
// over all their layers, and the upload of an EnvMap with its mip chain made by a vkCmdBlitImage
// chain (LINEAR, each level from the one before, each face on its own: what ref::envMipChain builds
// on the CPU).
#include <string>
#include <vector>

#include <vulkan/vulkan.h>
#include <glm/vec4.hpp>

#include "core/envmap.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// The format of every environment image (float: lavapipe's float filtering path, no 8-bit
// fixed-point weights; docs/CONVENTIONS.md "Texture filtering").
constexpr VkFormat kEnvFormat = VK_FORMAT_R32G32B32A32_SFLOAT;

// The push constants of shaders/envmap_convert.comp (std430: six 16-byte members), used by the
// converter (gpu/envmap_gpu.cpp) and the IBL bake's source cube (gpu/ibl_bake.cpp).
struct EnvConvertPush {
  glm::ivec4 types;  // source type, destination type, destination width, height
  glm::vec4 srcToViewer, srcUp, dstToViewer, dstUp;
  glm::vec4 lod;  // x: the explicit source LOD; y: 1 = manual cube lookup into the six faces
};
static_assert(sizeof(EnvConvertPush) == 96, "EnvConvertPush must match its push constant block");

// MOIRE_ENV_* of shaders/include/envmap.glsl.
inline int envShaderType(EnvMapType t) {
  switch (t) {
    case EnvMapType::LatLong:
      return 0;
    case EnvMapType::Sphere:
      return 1;
    case EnvMapType::Cube:
      return 2;
    case EnvMapType::Paraboloid:
      return 3;
  }
  return 0;
}

// An image with `layers` array layers and `levels` mip levels: cube-compatible with a CUBE view
// when `cube`, else with a 2D array view.
GpuImage createLayered(VkContext& ctx, uint32_t w, uint32_t h, uint32_t layers, bool cube,
                       VkImageUsageFlags usage, const std::string& name, uint32_t levels = 1);

// One image barrier over every layer of levels [baseLevel, baseLevel + levelCount).
void layersBarrier(VkCommandBuffer cmd, VkImage image, VkPipelineStageFlags2 srcStage,
                   VkAccessFlags2 srcAccess, VkImageLayout oldLayout,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess,
                   VkImageLayout newLayout, uint32_t baseLevel = 0,
                   uint32_t levelCount = VK_REMAINING_MIP_LEVELS);

// Records the clear of a one-level placeholder (every layer to zero) and its move to
// SHADER_READ_ONLY_OPTIMAL for `dstStage`: a descriptor that is never read on the taken branch
// must still be valid (spec 14.2.4), so unused environment bindings get one.
void recordPlaceholderClear(VkCommandBuffer cmd, VkImage image, VkPipelineStageFlags2 dstStage);

// Records the LINEAR blit chain of `im` (`layers` layers, `levels` levels, level 0 sw x sh): every
// level must be in TRANSFER_DST_OPTIMAL with level 0 written by a copy or blit (or made visible to
// them); each level ends SHADER_READ_ONLY_OPTIMAL, visible to `dstStage`. What
// recordEnvironmentUpload does after its copy, and what the IBL bake does after writing its
// source cube (gpu/ibl_gpu.cpp).
void recordBlitChain(VkCommandBuffer cmd, VkImage im, uint32_t sw, uint32_t sh, uint32_t layers,
                     uint32_t levels, VkPipelineStageFlags2 dstStage);

// Throws InputError when `in` is not a well-formed map of its type (image count, equal sizes,
// square cube faces).
void checkEnvMap(const EnvMap& in);

// An uploaded environment map. `image.view` is the CUBE view of a cube map and the 2D-array
// view of the others; `faces` is a 2D-array view of a cube map's six faces (the manual lookup;
// a cube-compatible image may have a 2D_ARRAY view: VkImageViewCreateInfo, "image view type
// compatibility"), null for the other types.
struct GpuEnvironment {
  GpuImage image;
  OwnedImageView faces;
  EnvMapType type = EnvMapType::LatLong;
  uint32_t levels = 1;
  VkImageView arrayView() const { return faces ? faces.get() : image.view.get(); }
};

// Records the upload of `env` (every image one layer, Vulkan's cube layer order) and, with
// `mipChain`, the blit chain of all its levels; every level ends SHADER_READ_ONLY_OPTIMAL,
// visible to `dstStage`. The staging buffer goes to `staging` (it must outlive the submission).
// Throws InputError for a malformed map, DeviceError when RGBA32F lacks sampled linear
// filtering or (with a chain) blits on this device.
GpuEnvironment recordEnvironmentUpload(VkContext& ctx, VkCommandBuffer cmd, const EnvMap& env,
                                       bool mipChain, VkPipelineStageFlags2 dstStage,
                                       std::vector<Buffer>& staging, const std::string& name);

}  // namespace moire::gpu
