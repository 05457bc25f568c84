#include "io/decoded_pixels.hpp"

#include "core/error.hpp"
#include "core/limits.hpp"

namespace moire {

void checkDecodeSize(int width, int height, int channels, const std::string& name) {
  if (width <= 0 || height <= 0 || channels <= 0)
    throw InputError(name, "",
                     "image has no pixels (" + std::to_string(width) + " x " +
                         std::to_string(height) + ", " + std::to_string(channels) + " channels)");
  const uint32_t maxSize = loadLimits().maxImageSize;
  if (static_cast<uint32_t>(width) > maxSize || static_cast<uint32_t>(height) > maxSize)
    throw InputError(name, "",
                     "image is " + std::to_string(width) + " x " + std::to_string(height) +
                         ", larger than --max-image-size " + std::to_string(maxSize));
  const size_t n =
      static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels);
  if (n > loadLimits().maxAssetMemory / sizeof(float))
    throw InputError(name, "",
                     std::to_string(width) + " x " + std::to_string(height) + " x " +
                         std::to_string(channels) + " channels is over --max-asset-memory " +
                         std::to_string(loadLimits().maxAssetMemory) + " bytes");
}

}  // namespace moire
