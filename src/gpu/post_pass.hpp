#pragma once
// The GPU post-processing pass (render.post), in one submission: FXAA 3.11 quality as three
// full-screen fragment passes (shaders/post_prepare.frag: linear -> sRGB-encoded + luma;
// fxaa_detect.frag: the early exit, marking edge pixels in a depth attachment; fxaa.frag: the
// edge search on the marked pixels only, drawn into the input image), or the compute
// dispatches shaders/smaa_edges / smaa_weights / smaa_blend.comp (SMAA 1x, with the tables of
// core/smaa.hpp uploaded once as images); then shaders/post_overlay.comp (the HUD, after the AA).
// Input and output are the renderers' linear float RGBA, so the pass can run on any image
// (GpuRenderer::postProcess).
#include <memory>
#include <string>

#include "core/image.hpp"
#include "core/settings.hpp"
#include "core/smaa.hpp"
#include "gpu/resources.hpp"
#include "gpu/vk_context.hpp"

namespace moire::gpu {

class PostPass {
 public:
  PostPass(VkContext& ctx, const std::string& shaderDir, const std::string& cacheDir);
  ~PostPass();
  // Runs the pass on `linear` (returned unchanged when postActive(s) is false). `depth` (red
  // channel, same size) feeds SMAA's depth edge detection; `passes`, when given and the method is
  // SMAA, receives the edge and weight images.
  ImageF run(const ImageF& linear, const PostSettings& s, const ImageF* depth = nullptr,
             SmaaPassImages* passes = nullptr);

  // The same pass on the device, in the caller's command buffer (GpuRenderer: the frame goes
  // from the geometry pass to the post pass without a host copy). plan() sets up a run of
  // width x height with `s` (postActive(s); not SMAA depth edges, whose depth comes from the
  // host); recordFromImage() copies `image` (RGBA32F or RGBA16F, that size, TRANSFER_SRC_OPTIMAL,
  // its writes available to COPY) into the pass's input and records the passes and the readback;
  // result() returns the image once that command buffer has completed.
  void plan(uint32_t width, uint32_t height, const PostSettings& s);
  void recordFromImage(VkCommandBuffer cmd, VkImage image,
                       VkFormat format = VK_FORMAT_R32G32B32A32_SFLOAT);
  ImageF result();
  // After recordFromImage: the pass's output image (RGBA32F, TRANSFER_SRC_OPTIMAL, its writes
  // available to transfers).
  VkImage outputImage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace moire::gpu
