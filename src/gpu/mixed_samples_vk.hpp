#pragma once
// The Vulkan side of a core/mixed_samples.hpp plan (render.aa.method = csaa on a device with
// VK_AMD_mixed_attachment_samples or VK_NV_framebuffer_mixed_samples): the structures chained
// into the mesh pipeline. Filled without a device, so tests check them for fake plans.
#include <vulkan/vulkan.h>

#include <vector>

#include "core/mixed_samples.hpp"

namespace moire::gpu {

// Holds the structures and what they point at; not copyable (pointers into itself).
struct MixedSampleState {
  bool active = false;
  VkSampleCountFlagBits colorSamples = VK_SAMPLE_COUNT_1_BIT;
  VkSampleCountFlagBits rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  // Dynamic rendering: the attachments' sample counts (the pipeline has no render pass to take
  // them from; VkAttachmentSampleCountInfoAMD, alias ...NV, chained to
  // VkGraphicsPipelineCreateInfo).
  VkAttachmentSampleCountInfoAMD attachments{VK_STRUCTURE_TYPE_ATTACHMENT_SAMPLE_COUNT_INFO_AMD};
  // NV only: coverage modulation off, and the MERGE reduction where
  // VK_NV_coverage_reduction_mode is enabled (both chained to the multisample state).
  bool modulation = false, reduction = false;
  VkPipelineCoverageModulationStateCreateInfoNV modulationInfo{
      VK_STRUCTURE_TYPE_PIPELINE_COVERAGE_MODULATION_STATE_CREATE_INFO_NV};
  VkPipelineCoverageReductionStateCreateInfoNV reductionInfo{
      VK_STRUCTURE_TYPE_PIPELINE_COVERAGE_REDUCTION_STATE_CREATE_INFO_NV};

  MixedSampleState() = default;
  MixedSampleState(const MixedSampleState&) = delete;
  MixedSampleState& operator=(const MixedSampleState&) = delete;

  // From a plan that is ok(); an inactive state (plain MSAA) otherwise.
  void fill(const MixedSamplesPlan& plan);
  // Chains the structures: rasterizationSamples into `ms` and the NV structures in front of
  // ms.pNext; the attachment counts in front of ci.pNext. Nothing changes when inactive.
  void attach(VkGraphicsPipelineCreateInfo& ci, VkPipelineMultisampleStateCreateInfo& ms);
};

// The device extensions a device with these caps enables for csaa (vk_context.cpp), in order.
std::vector<const char*> mixedSampleExtensions(const DeviceCaps& caps);

}  // namespace moire::gpu
