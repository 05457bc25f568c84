#pragma once
// One graphics pipeline shape shared by every full-screen pass: a vertex shader that makes one
// full-screen triangle from gl_VertexIndex (no vertex input), no culling, viewport and scissor
// dynamic, one blend-less state per colour attachment. Used by the environment background
// (gpu_renderer.cpp), the FXAA passes (post_pass.cpp) and the viewer's composite (presenter.cpp).
#include <functional>
#include <string>

#include "gpu/vk_context.hpp"

namespace moire::gpu {

struct FullscreenPipelineDesc {
  VkShaderModule vert = VK_NULL_HANDLE, frag = VK_NULL_HANDLE;
  const VkSpecializationInfo* fragSpecialization = nullptr;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  // Colour attachments, all written with the same mask (identical states: no independentBlend,
  // VUID-VkPipelineColorBlendStateCreateInfo-pAttachments-00605).
  uint32_t colorCount = 1;
  VkColorComponentFlags colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                         VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  // Depth: no test and no writes unless set.
  bool depthTest = false, depthWrite = false;
  VkCompareOp depthCompare = VK_COMPARE_OP_ALWAYS;
  // Dynamic rendering (spec 8.10) with these formats, or a render pass when renderPass is set.
  const VkFormat* colorFormats = nullptr;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  VkRenderPass renderPass = VK_NULL_HANDLE;
  VkPipelineCache cache = VK_NULL_HANDLE;
  // Last changes to the create info before creation (csaa's mixed-sample structures).
  std::function<void(VkGraphicsPipelineCreateInfo&, VkPipelineMultisampleStateCreateInfo&)> adjust;
  std::string name;
};

OwnedPipeline createFullscreenPipeline(const VkContext& ctx, const FullscreenPipelineDesc& d);

}  // namespace moire::gpu
