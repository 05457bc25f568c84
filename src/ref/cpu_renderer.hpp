#pragma once
// The CPU reference renderer: an independent software implementation of the Vulkan rules moire
// relies on (clipping, viewport transform, sub-pixel snapping, top-left fill rule, perspective-
// correct interpolation, depth test, blending, texture sampling with LOD from 2x2-quad
// derivatives, mip chains by the blit rule). No Vulkan header is included anywhere in src/ref.
#include <memory>
#include <optional>
#include <vector>

#include "core/renderer.hpp"

namespace moire {

struct CpuOptions {
  int threads = 0;  // 0: every hardware thread
};

std::unique_ptr<Renderer> makeCpuRenderer(const CpuOptions& options = {});

// render.texture.filter = ground_truth: the error of a render's estimate (ref/ground_truth.hpp,
// docs/techniques/ground-truth.md). Standard errors are of the pixel's linear colour, its worst
// RGB channel, through the shading (factor, vertex colour, light).
struct TruthErrorReport {
  int width = 0, height = 0;
  int pixels = 0;               // pixels written by a ground-truth fragment
  double worst = 0.0;           // the largest standard error
  double mean = 0.0;            // their mean
  long long samples = 0;        // texture lookups, over those pixels
  std::vector<float> perPixel;  // width x height, row 0 at the top; -1: no ground truth there
};
// The last render's report on `renderer` when it is the CPU reference and some pixel was a
// ground-truth estimate; nullopt otherwise (the GPU path, other filters).
std::optional<TruthErrorReport> groundTruthError(const Renderer& renderer);

// The geometry-AA ground truth (docs/techniques/msaa-and-sample-patterns.md, "Measured quality and
// cost"): this reference with k x k stratified samples per pixel (one at the centre of each cell of
// a k x k grid: FSAA by k at one sample) and a box filter over the pixel; render.aa and render.post
// are ignored. k = 32 gives 1024 samples.
ImageF renderAaGroundTruth(const Scene& scene, RenderSettings settings, int k = 32);

}  // namespace moire
