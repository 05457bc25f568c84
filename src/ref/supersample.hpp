#pragma once
// The ground truth the AA features are measured against (docs/techniques/fxaa.md, "Measured quality
// and cost"): the CPU reference at k times the image size, box-filtered down. With MSAA 4x on top
// that is 4 k^2 samples per pixel, each on a regular sub-grid. Post-processing is off in the ground
// truth.
#include "core/renderer.hpp"

namespace moire::ref {

// Averages each k x k block of `big` (linear values) into one pixel. big's size must be a
// multiple of k; throws std::invalid_argument otherwise.
ImageF boxDownsample(const ImageF& big, int k);

// Renders `scene` with `renderer` at (k * width) x (k * height), same camera, MSAA `samples`,
// render.post off, and box-filters it down to width x height.
ImageF renderSupersampled(Renderer& renderer, const Scene& scene, RenderSettings settings, int k,
                          int samples = 4);

}  // namespace moire::ref
