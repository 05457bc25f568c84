#pragma once
// The parts of GpuRenderer that only Vulkan-aware code may use (src/gpu, src/viewer): the device
// it renders with, so a caller can share it (the viewer presents with it on the same queue).
#include "gpu/gpu_renderer.hpp"
#include "gpu/vk_context.hpp"

namespace moire {

struct GpuRenderer::Internals {
  static gpu::VkContext& context(GpuRenderer& r);
};

}  // namespace moire
