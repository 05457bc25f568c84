#pragma once
// The GPU temporal AA resolve (render.post.method = taa; docs/techniques/taa.md): two compute
// dispatches, shaders/taa_motion.comp (motion of each pixel centre from the depth, the
// disocclusion test) and taa_resolve.comp (Catmull-Rom history fetch, clamp / variance clip,
// exponential blend, the debug view). The history and the previous depth stay in device images
// between runs; this frame's colour and depth come from the host (the renderer reads the
// jittered frame back with its depth, as for SMAA's depth edges).
#include <memory>
#include <string>

#include "core/image.hpp"
#include "core/taa.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

class TaaPass {
 public:
  TaaPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  ~TaaPass();
  // ref::TaaHistory::resolve's contract: `color` and `depth` (red) of p's size; returns the
  // resolved frame or the debug view; the resolved frame becomes the history.
  ImageF resolve(const ImageF& color, const ImageF& depth, const TaaParams& p);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire::gpu
