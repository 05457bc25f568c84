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

// The geometry-AA ground truth (docs/techniques/msaa-and-sample-patterns.md, "Measured quality and
// cost"): this reference with k x k stratified samples per pixel (one at the centre of each cell of
// a k x k grid: FSAA by k at one sample) and a box filter over the pixel; render.aa and render.post
// are ignored. k = 32 gives 1024 samples.
ImageF renderAaGroundTruth(const Scene& scene, RenderSettings settings, int k = 32);

}  // namespace moire
