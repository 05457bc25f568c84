#include "core/settings.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace moire {

void validateAgainstDevice(const RenderSettings& s, const DeviceCaps& caps,
                           const std::string& file) {
  const std::vector<int> counts = caps.supportedSampleCounts();
  if (std::find(counts.begin(), counts.end(), s.aa.samples) == counts.end())
    throw InputError(file, "render.aa.samples",
                     std::to_string(s.aa.samples) + " samples is not supported by " + caps.name +
                         "; supported sample counts: " + joinInts(counts));
  const auto maxDim = static_cast<int64_t>(caps.maxImageDimension2D);
  if (s.width > maxDim || s.height > maxDim)
    throw InputError(file, "image",
                     std::to_string(s.width) + "x" + std::to_string(s.height) +
                         " exceeds the device's maxImageDimension2D of " + std::to_string(maxDim));
}

}  // namespace moire
