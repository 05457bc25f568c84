#pragma once
// The CPU reference renderer: an independent software implementation of the Vulkan rules moire
// relies on (clipping, viewport transform, sub-pixel snapping, top-left fill rule, perspective-
// correct interpolation, depth test, blending, texture sampling with LOD from 2x2-quad
// derivatives, mip chains by the blit rule). No Vulkan header is included anywhere in src/ref.
#include <memory>

#include "core/renderer.hpp"

namespace moire {

struct CpuOptions {
  int threads = 0;  // 0: every hardware thread
};

std::unique_ptr<Renderer> makeCpuRenderer(const CpuOptions& options = {});

}  // namespace moire
