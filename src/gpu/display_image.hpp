#pragma once
// The frame left on the device for a presenter (the viewer): a sampled RGBA32F copy of the
// renderer's final image, written at the end of the frame's command buffer and left in
// SHADER_READ_ONLY_OPTIMAL, visible to fragment shaders of every later submission on the queue
// (a barrier's second scope covers commands later in submission order, spec "Pipeline
// Barriers"). No host copy.
#include <cstdint>

#include "core/image.hpp"
#include "gpu/resources.hpp"

namespace moire::gpu {

// `src` (w x h, RGBA32F or RGBA16F, in TRANSFER_SRC_OPTIMAL with its writes available to any
// transfer stage) into `display` (made or remade to w x h). The previous use of `display` (a
// presenter's sampled reads, another frame's copy) is ordered before the copy.
void recordToDisplay(VkContext& ctx, VkCommandBuffer cmd, VkImage src, VkFormat srcFormat,
                     uint32_t w, uint32_t h, GpuImage& display);
// The pixels of `display` (as recordToDisplay left it), waited for: what a presenter shows, for a
// screenshot of a frame that cannot be rendered again (a TAA frame would advance the history).
// The image is left as it was for the presenter.
ImageF readDisplay(VkContext& ctx, const GpuImage& display);

}  // namespace moire::gpu
