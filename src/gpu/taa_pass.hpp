#pragma once
// The GPU temporal AA resolve (render.post.method = taa; docs/techniques/taa.md): two compute
// dispatches, shaders/taa_motion.comp (motion of each pixel centre from the depth, the
// disocclusion test) and taa_resolve.comp (Catmull-Rom history fetch, clamp / variance clip,
// exponential blend, the debug view). The history and the previous depth stay in device images
// between runs. This frame's colour and depth come from the renderer's targets on the device
// (record, in the frame's own command buffer), or from the host (resolve: frames the renderer
// makes on the host, FSAA, bands, emulated locations).
#include <memory>
#include <string>

#include "core/image.hpp"
#include "core/taa.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

// Frames in flight at once (the renderer's frame slots): each slot has its own uniforms and
// readback buffer; the history and the other images are shared, each run ordered after the one
// before by the queue (submission order) and a barrier.
constexpr int kTaaSlots = 2;
struct TaaRun {
  int slot = 0;
  bool readback = true;         // the output to the slot's buffer, for result(slot)
  GpuImage* display = nullptr;  // and/or copied into a presenter's image (gpu/display_image)
};

class TaaPass {
 public:
  TaaPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  ~TaaPass();
  // ref::TaaHistory::resolve's contract: `color` and `depth` (red) of p's size; returns the
  // resolved frame or the debug view; the resolved frame becomes the history.
  ImageF resolve(const ImageF& color, const ImageF& depth, const TaaParams& p);
  static constexpr int kSlots = kTaaSlots;
  using Run = TaaRun;
  // The same on the device, recorded into `cmd` after the frame's geometry pass: `color` the
  // frame's RGBA32F colour target in TRANSFER_SRC_OPTIMAL (its writes available to transfers),
  // `depth` sample 0's depth as one float a texel, row by row (written by a transfer), both of
  // p's size. result(run.slot) gives the output once the submission has completed.
  void record(VkCommandBuffer cmd, VkImage color, VkBuffer depth, const TaaParams& p,
              const TaaRun& run = TaaRun{});
  ImageF result(int slot = 0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire::gpu
