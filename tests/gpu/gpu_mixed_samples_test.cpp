// The Vulkan structures of a csaa pipeline on a mixed-sample device
// (docs/techniques/msaa-and-sample-patterns.md), for plans made from hand-written device
// capabilities: no device is created (lavapipe has neither extension, so this configuration never
// runs here; docs/techniques/msaa-and-sample-patterns.md says so).
#include "gpu/mixed_samples_vk.hpp"

#include <gtest/gtest.h>

namespace moire::gpu {
namespace {

MixedSamplesPlan plan(MixedSamplesExtension ext, int n, int m, bool modulationOff, bool merge) {
  MixedSamplesPlan p;
  p.extension = ext;
  p.rasterizationSamples = p.depthSamples = n;
  p.colorSamples = m;
  p.coverageModulationOff = modulationOff;
  p.coverageReductionMerge = merge;
  return p;
}

TEST(GpuMixedSamples, AmdChainsTheAttachmentCountsOnly) {
  MixedSampleState st;
  st.fill(plan(MixedSamplesExtension::Amd, 16, 4, false, false));
  VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_4_BIT;
  st.attach(ci, ms);
  EXPECT_EQ(ms.rasterizationSamples, VK_SAMPLE_COUNT_16_BIT);
  EXPECT_EQ(ms.pNext, nullptr);
  ASSERT_EQ(ci.pNext, &st.attachments);
  EXPECT_EQ(st.attachments.sType, VK_STRUCTURE_TYPE_ATTACHMENT_SAMPLE_COUNT_INFO_AMD);
  EXPECT_EQ(st.attachments.pNext, &ri) << "the rendering info stays in the chain";
  ASSERT_EQ(st.attachments.colorAttachmentCount, 1u);
  EXPECT_EQ(st.attachments.pColorAttachmentSamples[0], VK_SAMPLE_COUNT_4_BIT);
  EXPECT_EQ(st.attachments.depthStencilAttachmentSamples, VK_SAMPLE_COUNT_16_BIT);
}

TEST(GpuMixedSamples, NvAddsModulationNoneAndMerge) {
  MixedSampleState st;
  st.fill(plan(MixedSamplesExtension::Nv, 8, 2, true, true));
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  VkPipelineSampleLocationsStateCreateInfoEXT other{
      VK_STRUCTURE_TYPE_PIPELINE_SAMPLE_LOCATIONS_STATE_CREATE_INFO_EXT};
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
                                          &other};
  st.attach(ci, ms);
  EXPECT_EQ(ms.rasterizationSamples, VK_SAMPLE_COUNT_8_BIT);
  // ms -> modulation -> reduction -> whatever was chained before.
  ASSERT_EQ(ms.pNext, &st.modulationInfo);
  EXPECT_EQ(st.modulationInfo.coverageModulationMode, VK_COVERAGE_MODULATION_MODE_NONE_NV);
  EXPECT_EQ(st.modulationInfo.coverageModulationTableEnable, VK_FALSE);
  ASSERT_EQ(st.modulationInfo.pNext, &st.reductionInfo);
  EXPECT_EQ(st.reductionInfo.coverageReductionMode, VK_COVERAGE_REDUCTION_MODE_MERGE_NV);
  EXPECT_EQ(st.reductionInfo.pNext, &other);
  EXPECT_EQ(st.attachments.pColorAttachmentSamples[0], VK_SAMPLE_COUNT_2_BIT);
  EXPECT_EQ(st.attachments.depthStencilAttachmentSamples, VK_SAMPLE_COUNT_8_BIT);
}

TEST(GpuMixedSamples, APlanThatIsNotOkChangesNothing) {
  MixedSampleState st;
  MixedSamplesPlan p = plan(MixedSamplesExtension::Nv, 8, 2, true, false);
  p.whyNot = "no";
  st.fill(p);
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_4_BIT;
  st.attach(ci, ms);
  EXPECT_FALSE(st.active);
  EXPECT_EQ(ms.rasterizationSamples, VK_SAMPLE_COUNT_4_BIT);
  EXPECT_EQ(ms.pNext, nullptr);
  EXPECT_EQ(ci.pNext, nullptr);
}

TEST(GpuMixedSamples, ExtensionsToEnable) {
  DeviceCaps c;
  EXPECT_TRUE(mixedSampleExtensions(c).empty());
  c.mixedSamplesNv = true;
  c.coverageReductionNv = true;
  const auto nv = mixedSampleExtensions(c);
  ASSERT_EQ(nv.size(), 2u);
  EXPECT_STREQ(nv[0], VK_NV_FRAMEBUFFER_MIXED_SAMPLES_EXTENSION_NAME);
  EXPECT_STREQ(nv[1], VK_NV_COVERAGE_REDUCTION_MODE_EXTENSION_NAME);
  c = DeviceCaps{};
  c.mixedSamplesAmd = true;
  ASSERT_EQ(mixedSampleExtensions(c).size(), 1u);
  EXPECT_STREQ(mixedSampleExtensions(c)[0], VK_AMD_MIXED_ATTACHMENT_SAMPLES_EXTENSION_NAME);
}

}  // namespace
}  // namespace moire::gpu
