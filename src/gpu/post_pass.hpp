#pragma once
// The GPU post-processing pass (render.post): three compute dispatches in one submission —
// shaders/post_prepare.comp (linear -> sRGB-encoded + luma), shaders/fxaa.comp (FXAA 3.11
// quality) and shaders/post_overlay.comp (the HUD, after the AA). Input and output are the
// renderers' linear float RGBA, so the pass can run on any image (GpuRenderer::postProcess).
#include <memory>
#include <string>

#include "core/image.hpp"
#include "core/settings.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

class PostPass {
 public:
  PostPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  ~PostPass();
  // Runs the pass on `linear` (returned unchanged when postActive(s) is false).
  ImageF run(const ImageF& linear, const PostSettings& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire::gpu
