#include "core/aa_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace moire {

int edgeGreyLevels(const ImageF& image, int minPixels) {
  std::map<int, int> count;
  for (size_t i = 0; i < image.pixels.size(); i += 4) {
    const float v = image.pixels[i];
    // Half a bin away from 0 and 1: float rounding of a full or empty pixel is not a level.
    if (v <= 0.5f / 128.0f || v >= 1.0f - 0.5f / 128.0f) continue;
    ++count[static_cast<int>(std::lround(v * 128.0f))];
  }
  int levels = 0;
  for (const auto& [level, n] : count) levels += n >= minPixels ? 1 : 0;
  return levels;
}

double psnrRgb(const ImageF& test, const ImageF& reference) {
  if (test.width != reference.width || test.height != reference.height)
    throw std::invalid_argument("psnrRgb: the images differ in size");
  double se = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < test.pixels.size(); i += 4)
    for (size_t c = 0; c < 3; ++c) {
      const double d = std::clamp(double(test.pixels[i + c]), 0.0, 1.0) -
                       std::clamp(double(reference.pixels[i + c]), 0.0, 1.0);
      se += d * d;
      ++n;
    }
  if (se == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(static_cast<double>(n) / se);
}

}  // namespace moire
