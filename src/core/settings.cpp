#include "core/settings.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace moire {

void validateAgainstDevice(const RenderSettings& s, const DeviceCaps& caps,
                           const std::string& file) {
  const std::vector<int> counts = caps.supportedSampleCounts();
  // The emulation renders one single-sample pass per sample: any count works there.
  const bool emulated = locationsPath(s.aa, caps, file) == LocationsPath::Emulated;
  if (!emulated && std::find(counts.begin(), counts.end(), s.aa.rasterSamples()) == counts.end())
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

LocationsPath locationsPath(const AaSettings& aa, const DeviceCaps& caps, const std::string& file) {
  if (aa.rasterSamples() == 1 && aa.pattern == SamplePattern::Standard)
    return LocationsPath::Hardware;
  switch (aa.sampleLocations) {
    case SampleLocationsMode::Emulated:
      return LocationsPath::Emulated;
    case SampleLocationsMode::Extension:
      if (!caps.sampleLocations)
        throw InputError(file, "render.aa.sample_locations",
                         "extension: " + caps.name +
                             " does not offer VK_EXT_sample_locations (lavapipe does not implement "
                             "it); use emulated or auto");
      return LocationsPath::Extension;
    case SampleLocationsMode::Auto:
      if (aa.pattern == SamplePattern::Standard) return LocationsPath::Hardware;
      return caps.sampleLocations ? LocationsPath::Extension : LocationsPath::Emulated;
  }
  return LocationsPath::Hardware;
}

}  // namespace moire
