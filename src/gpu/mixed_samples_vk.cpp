#include "gpu/mixed_samples_vk.hpp"

namespace moire::gpu {

void MixedSampleState::fill(const MixedSamplesPlan& plan) {
  active = modulation = reduction = false;
  attachments = {VK_STRUCTURE_TYPE_ATTACHMENT_SAMPLE_COUNT_INFO_AMD};
  modulationInfo = {VK_STRUCTURE_TYPE_PIPELINE_COVERAGE_MODULATION_STATE_CREATE_INFO_NV};
  reductionInfo = {VK_STRUCTURE_TYPE_PIPELINE_COVERAGE_REDUCTION_STATE_CREATE_INFO_NV};
  if (!plan.ok()) return;
  active = true;
  colorSamples = static_cast<VkSampleCountFlagBits>(plan.colorSamples);
  rasterizationSamples = static_cast<VkSampleCountFlagBits>(plan.rasterizationSamples);
  attachments.colorAttachmentCount = 1;
  attachments.pColorAttachmentSamples = &colorSamples;
  attachments.depthStencilAttachmentSamples = static_cast<VkSampleCountFlagBits>(plan.depthSamples);
  modulation = plan.coverageModulationOff;
  // Spec "Coverage Modulation": NONE leaves the colour as the fragment shader wrote it (the
  // CSAA meaning: a stored colour, not one scaled by how many of its coverage samples passed).
  modulationInfo.coverageModulationMode = VK_COVERAGE_MODULATION_MODE_NONE_NV;
  modulationInfo.coverageModulationTableEnable = VK_FALSE;
  reduction = plan.coverageReductionMerge;
  // Spec "Coverage Reduction": MERGE, a colour sample is covered when any of the rasterization
  // samples associated with it is.
  reductionInfo.coverageReductionMode = VK_COVERAGE_REDUCTION_MODE_MERGE_NV;
}

void MixedSampleState::attach(VkGraphicsPipelineCreateInfo& ci,
                              VkPipelineMultisampleStateCreateInfo& ms) {
  if (!active) return;
  ms.rasterizationSamples = rasterizationSamples;
  if (reduction) {
    reductionInfo.pNext = ms.pNext;
    ms.pNext = &reductionInfo;
  }
  if (modulation) {
    modulationInfo.pNext = ms.pNext;
    ms.pNext = &modulationInfo;
  }
  attachments.pNext = ci.pNext;
  ci.pNext = &attachments;
}

std::vector<const char*> mixedSampleExtensions(const DeviceCaps& caps) {
  std::vector<const char*> out;
  if (caps.mixedSamplesAmd) {
    out.push_back(VK_AMD_MIXED_ATTACHMENT_SAMPLES_EXTENSION_NAME);
  } else if (caps.mixedSamplesNv) {
    out.push_back(VK_NV_FRAMEBUFFER_MIXED_SAMPLES_EXTENSION_NAME);
    // Its feature (coverageReductionMode) is enabled with it in vk_context.cpp.
    if (caps.coverageReductionNv) out.push_back(VK_NV_COVERAGE_REDUCTION_MODE_EXTENSION_NAME);
  }
  return out;
}

}  // namespace moire::gpu
