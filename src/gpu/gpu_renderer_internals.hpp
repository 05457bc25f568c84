#pragma once
// The parts of GpuRenderer that only Vulkan-aware code may use (src/gpu, src/viewer): the device
// it renders with, so a caller can share it (the viewer presents with it on the same queue).
#include "gpu/gpu_renderer.hpp"
#include "gpu/vk_context.hpp"

namespace moire {

struct GpuRenderer::Internals {
  static gpu::VkContext& context(GpuRenderer& r);
  // The image of the last completed frame submitted without readback (submitFrame(..., false),
  // waited for): RGBA32F, SHADER_READ_ONLY_OPTIMAL, visible to fragment shaders of later
  // submissions on the renderer's queue. Valid until the next frame of its slot (two
  // submitFrame calls later), releaseCachedTargets or the renderer's end; null when there is
  // none.
  struct Display {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    uint32_t width = 0, height = 0;
  };
  static Display display(GpuRenderer& r);
  // That image's pixels (gpu/display_image readDisplay); empty when there is none.
  static ImageF readDisplay(GpuRenderer& r);
};

}  // namespace moire
