#include "core/mixed_samples.hpp"

#include <algorithm>

namespace moire {

namespace {
bool has(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
}  // namespace

MixedSamplesPlan planMixedSamples(const AaSettings& aa, const DeviceCaps& caps) {
  MixedSamplesPlan p;
  const int n = aa.samples, m = aa.colorSamples;
  if (!caps.mixedSamplesAmd && !caps.mixedSamplesNv) {
    p.whyNot = caps.name +
               " offers neither VK_AMD_mixed_attachment_samples nor "
               "VK_NV_framebuffer_mixed_samples";
    return p;
  }
  // AMD first where a device offered both (none known does): its rule needs no extra state.
  p.extension = caps.mixedSamplesAmd ? MixedSamplesExtension::Amd : MixedSamplesExtension::Nv;
  const char* ext =
      caps.mixedSamplesAmd ? "VK_AMD_mixed_attachment_samples" : "VK_NV_framebuffer_mixed_samples";
  p.rasterizationSamples = n;
  p.depthSamples = n;
  p.colorSamples = m;
  // The scene file already requires 1 <= color_samples < samples (io/scene_file.cpp).
  if (!(m >= 1 && m < n)) {
    p.whyNot = "csaa needs 1 <= color_samples < samples (" + std::to_string(m) + ", " +
               std::to_string(n) + ")";
    return p;
  }
  // Attachment counts: framebufferDepthSampleCounts for the N-sample depth, and
  // framebufferColorSampleCounts for the M-sample colour (spec "Limits").
  if (!has(caps.depthSampleCounts, n)) {
    p.whyNot = caps.name + " has no " + std::to_string(n) +
               "-sample depth attachments (framebufferDepthSampleCounts: " +
               joinInts(caps.depthSampleCounts) + ")";
    return p;
  }
  if (!has(caps.colorSampleCounts, m)) {
    p.whyNot = caps.name + " has no " + std::to_string(m) +
               "-sample colour attachments (framebufferColorSampleCounts: " +
               joinInts(caps.colorSampleCounts) + ")";
    return p;
  }
  // The coverage samples sit at the device's standard positions for N samples: placing them
  // elsewhere needs VK_EXT_sample_locations with N-sample depth, not driven on this path.
  if (aa.pattern != SamplePattern::Standard || aa.sampleLocations != SampleLocationsMode::Auto) {
    p.whyNot = "csaa on the GPU (" + std::string(ext) +
               ") uses the standard sample positions: render.aa.pattern must be standard and "
               "render.aa.sample_locations auto";
    return p;
  }
  if (aa.alphaToCoverage) {
    // Alpha-to-coverage with fewer colour than coverage samples is left unspecified by both
    // extensions' texts; refused rather than guessed.
    p.whyNot = "csaa on the GPU does not combine with render.aa.alpha_to_coverage";
    return p;
  }
  if (p.extension == MixedSamplesExtension::Nv) {
    p.coverageModulationOff = true;
    if (caps.coverageReductionNv) {
      p.coverageReductionMerge = true;
      const bool listed =
          std::any_of(caps.coverageMergeCombinations.begin(), caps.coverageMergeCombinations.end(),
                      [&](const DeviceCaps::MixedSampleCombination& c) {
                        return c.rasterization == n && c.color == m && c.depth == n;
                      });
      if (!listed) {
        p.whyNot =
            caps.name + " lists no MERGE coverage reduction for " + std::to_string(n) +
            " rasterization / " + std::to_string(m) + " colour / " + std::to_string(n) +
            " depth samples (vkGetPhysicalDeviceSupportedFramebufferMixedSamplesCombinationsNV)";
        return p;
      }
    }
  }
  return p;
}

}  // namespace moire
