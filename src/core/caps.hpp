#pragma once
// What a renderer's device can do, as `moire info` reports it and as settings are validated
// against. The CPU reference reports what it implements.
#include <cstdint>
#include <string>
#include <vector>

namespace moire {

struct DeviceCaps {
  std::string name;
  std::string driver;                     // driver name and info
  std::string apiVersion;                 // "1.3.230"
  std::string deviceType;                 // "cpu", "discrete-gpu", ...
  std::vector<int> colorSampleCounts{1};  // framebufferColorSampleCounts
  std::vector<int> depthSampleCounts{1};  // framebufferDepthSampleCounts
  bool sampleLocations = false;           // VK_EXT_sample_locations
  // VK_AMD_mixed_attachment_samples or VK_NV_framebuffer_mixed_samples (CSAA / EQAA hardware).
  bool mixedSamples = false;
  // Which one (mixedSamples is either), and VK_NV_coverage_reduction_mode with the
  // (rasterization, colour, depth) sample counts its
  // vkGetPhysicalDeviceSupportedFramebufferMixedSamplesCombinationsNV lists for MERGE. The GPU
  // path renders render.aa.method = csaa through them (core/mixed_samples.hpp).
  bool mixedSamplesAmd = false, mixedSamplesNv = false, coverageReductionNv = false;
  struct MixedSampleCombination {
    int rasterization = 0, color = 0, depth = 0;
  };
  std::vector<MixedSampleCombination> coverageMergeCombinations;
  // Renders render.aa.method = csaa with the CPU reference's model (the CPU reference). GPU
  // devices leave it false; there core/mixed_samples.hpp decides per setting.
  bool csaa = false;
  // VkPhysicalDeviceSampleLocationsPropertiesEXT (meaningful when sampleLocations is true).
  struct SampleLocationLimits {
    std::vector<int> sampleCounts;                 // sampleLocationSampleCounts
    uint32_t maxGridWidth = 0, maxGridHeight = 0;  // maxSampleLocationGridSize
    float rangeMin = 0.0f, rangeMax = 0.0f;        // sampleLocationCoordinateRange
    int subPixelBits = 0;                          // sampleLocationSubPixelBits
    bool variable = false;                         // variableSampleLocations
  } sampleLocationLimits;
  // VkPhysicalDeviceSubgroupProperties: quad operations in fragment shaders (FXAA's detect pass
  // shares neighbours across each 2x2 quad with them, shaders/fxaa_detect.frag).
  bool fragmentQuadOps = false;
  bool samplerAnisotropy = false;
  float maxSamplerAnisotropy = 1.0f;
  int subPixelPrecisionBits = 8;
  int subTexelPrecisionBits = 8;
  int mipmapPrecisionBits = 4;
  uint32_t maxImageDimension2D = 16384;

  // Sample counts usable for a colour + depth render target.
  std::vector<int> supportedSampleCounts() const;
};

std::string joinInts(const std::vector<int>& v, const char* sep = ", ");

}  // namespace moire
