#include "core/settings.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/mixed_samples.hpp"
#include "core/sample_patterns.hpp"

namespace moire {

void validateAgainstDevice(const RenderSettings& s, const DeviceCaps& caps,
                           const std::string& file) {
  // CSAA / EQAA needs colour attachments with fewer samples than the rasterizer; Vulkan has that
  // only through the mixed-sample extensions (core/mixed_samples.hpp checks the counts).
  const bool gpuCsaa = s.aa.method == AaMethod::Csaa && !caps.csaa;
  if (gpuCsaa) {
    const MixedSamplesPlan plan = planMixedSamples(s.aa, caps);
    if (!plan.ok())
      throw InputError(file, "render.aa.method",
                       "csaa runs on the CPU reference only (--backend cpu): " + plan.whyNot);
  }
  const std::vector<int> counts = caps.supportedSampleCounts();
  // The emulation renders one single-sample pass per sample: any count works there.
  const bool emulated = locationsPath(s.aa, caps, file) == LocationsPath::Emulated;
  if (!gpuCsaa && !emulated &&
      std::find(counts.begin(), counts.end(), s.aa.rasterSamples()) == counts.end())
    throw InputError(file, "render.aa.samples",
                     std::to_string(s.aa.samples) + " samples is not supported by " + caps.name +
                         "; supported sample counts: " + joinInts(counts) +
                         " (render.aa.sample_locations = emulated takes any count)");
  if (s.aa.method == AaMethod::Fsaa) {
    const int64_t k = s.aa.fsaaFactor;
    if (int64_t{s.width} * k > caps.maxImageDimension2D ||
        int64_t{s.height} * k > caps.maxImageDimension2D)
      throw InputError(file, "render.aa.fsaa_factor",
                       std::to_string(k) + " x " + std::to_string(s.width) + "x" +
                           std::to_string(s.height) +
                           " exceeds the device's maxImageDimension2D of " +
                           std::to_string(caps.maxImageDimension2D));
  }
  const auto maxDim = static_cast<int64_t>(caps.maxImageDimension2D);
  if (s.width > maxDim || s.height > maxDim)
    throw InputError(file, "image",
                     std::to_string(s.width) + "x" + std::to_string(s.height) +
                         " exceeds the device's maxImageDimension2D of " + std::to_string(maxDim));
}

std::string extensionLimitation(const AaSettings& aa, const DeviceCaps& caps) {
  const DeviceCaps::SampleLocationLimits& l = caps.sampleLocationLimits;
  const int n = aa.rasterSamples();
  // VUID-VkSampleLocationsInfoEXT-sampleLocationsPerPixel-01526: the count must be in
  // sampleLocationSampleCounts.
  if (std::find(l.sampleCounts.begin(), l.sampleCounts.end(), n) == l.sampleCounts.end())
    return std::to_string(n) + " samples is not in " + caps.name +
           "'s sampleLocationSampleCounts (" + joinInts(l.sampleCounts) + ")";
  std::vector<glm::vec2> pos;
  try {
    pos = samplePattern(aa);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  // Spec "Custom Sample Locations": locations are clamped to sampleLocationCoordinateRange and
  // rounded to sampleLocationSubPixelBits; a pattern off that grid would land elsewhere than the
  // CPU reference puts it, so it is not taken (the emulation reproduces any 1/256 position).
  const float grid = std::ldexp(1.0f, l.subPixelBits);
  for (const glm::vec2& p : pos)
    for (const float c : {p.x, p.y}) {
      if (c < l.rangeMin || c > l.rangeMax)
        return "position " + std::to_string(c) + " is outside sampleLocationCoordinateRange [" +
               std::to_string(l.rangeMin) + ", " + std::to_string(l.rangeMax) + "]";
      if (std::abs(c * grid - std::round(c * grid)) > 1e-6f)
        return "position " + std::to_string(c) + " is not a multiple of 1/" +
               std::to_string(static_cast<int>(grid)) +
               " (sampleLocationSubPixelBits = " + std::to_string(l.subPixelBits) + ")";
    }
  return "";
}

LocationsPath locationsPath(const AaSettings& aa, const DeviceCaps& caps, const std::string& file) {
  if (aa.rasterSamples() == 1 && aa.pattern == SamplePattern::Standard)
    return LocationsPath::Hardware;
  switch (aa.sampleLocations) {
    case SampleLocationsMode::Emulated:
      return LocationsPath::Emulated;
    case SampleLocationsMode::Extension: {
      if (!caps.sampleLocations)
        throw InputError(file, "render.aa.sample_locations",
                         "extension: " + caps.name +
                             " does not offer VK_EXT_sample_locations (lavapipe does not implement "
                             "it); use emulated or auto");
      const std::string why = extensionLimitation(aa, caps);
      if (!why.empty())
        throw InputError(file, "render.aa.sample_locations",
                         "extension: " + why + "; use emulated or auto");
      return LocationsPath::Extension;
    }
    case SampleLocationsMode::Auto:
      if (aa.pattern == SamplePattern::Standard) return LocationsPath::Hardware;
      // The extension only where it reproduces the pattern exactly; else the emulation, which
      // takes any count and position.
      return caps.sampleLocations && extensionLimitation(aa, caps).empty()
                 ? LocationsPath::Extension
                 : LocationsPath::Emulated;
  }
  return LocationsPath::Hardware;
}

}  // namespace moire
