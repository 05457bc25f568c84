#pragma once
// CSAA / EQAA on the GPU (render.aa.method = csaa): whether a device renders it through
// a mixed-sample extension, and the pipeline and attachment configuration it takes. Pure CPU (no
// Vulkan types), so the decision is unit-tested for devices this machine does not have; the GPU
// path (gpu/mixed_samples_vk.hpp) turns the plan into Vulkan structures.
//
// The two extensions (Vulkan spec, "Mixed Attachment Samples" / "Framebuffer Mixed Samples"):
//  - VK_AMD_mixed_attachment_samples: colour attachments may have fewer samples than the
//    depth/stencil attachment; rasterizationSamples must equal the largest attachment sample count
//    (VUID-VkGraphicsPipelineCreateInfo-subpass-01505), here the depth's N.
//  - VK_NV_framebuffer_mixed_samples: rasterizationSamples N may exceed the colour attachment's M
//    (VUID-VkGraphicsPipelineCreateInfo-subpass-01412: M <= N); a depth attachment with depth test
//    must have N samples (-01411). Colour coverage is reduced from N to M samples; with coverage
//    modulation off (VkPipelineCoverageModulationStateCreateInfoNV, mode NONE) the colour is
//    written as it is, not scaled by the covered fraction. VK_NV_coverage_reduction_mode makes
//    the reduction explicit (MERGE: a colour sample is covered when any of its raster samples is)
//    and then the (mode, N, M, depth) combination must be one the device lists
//    (VUID-VkGraphicsPipelineCreateInfo-coverageReductionMode-02722).
// With dynamic rendering the attachment sample counts reach the pipeline through
// VkAttachmentSampleCountInfoAMD (= ...NV) chained to VkGraphicsPipelineCreateInfo.
//
// What the hardware computes is not the CPU reference's model (docs/RENDERING.md "CSAA / EQAA":
// each coverage sample points at one of M entries, chosen as fragments arrive): each colour sample
// has a fixed set of coverage samples, so the GPU and CPU results differ and are not held to a
// parity gate.
#include <string>

#include "core/caps.hpp"
#include "core/settings.hpp"

namespace moire {

enum class MixedSamplesExtension { None, Amd, Nv };

struct MixedSamplesPlan {
  MixedSamplesExtension extension = MixedSamplesExtension::None;
  int rasterizationSamples = 0;  // VkPipelineMultisampleStateCreateInfo::rasterizationSamples
  int colorSamples = 0;          // the colour attachment (resolved to 1 sample as under MSAA)
  int depthSamples = 0;          // the depth attachment
  // NV: VkPipelineCoverageModulationStateCreateInfoNV with coverageModulationMode NONE.
  bool coverageModulationOff = false;
  // NV with VK_NV_coverage_reduction_mode: VkPipelineCoverageReductionStateCreateInfoNV MERGE.
  bool coverageReductionMerge = false;
  std::string whyNot;  // why the device cannot (empty when it can)
  bool ok() const { return extension != MixedSamplesExtension::None && whyNot.empty(); }
};

// The plan for render.aa.method = csaa with aa.samples coverage (rasterization and depth) samples
// and aa.colorSamples colour samples on `caps`. whyNot names the device and the reason when it
// cannot: no extension, a count it lacks, a sample pattern it cannot place, a combination
// VK_NV_coverage_reduction_mode does not list.
MixedSamplesPlan planMixedSamples(const AaSettings& aa, const DeviceCaps& caps);

}  // namespace moire
