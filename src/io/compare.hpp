#pragma once
// Image comparison for `moire compare` and the parity harness: OpenImageIO's
// ImageBufAlgo::compare underneath, plus the worst pixel and a heat map.
#include <string>

#include "core/image.hpp"

namespace moire {

struct CompareMetrics {
  int width = 0, height = 0;
  double maxAbs = 0.0;      // largest |a - b| over every channel of every pixel
  double meanAbs = 0.0;     // mean |a - b| over every channel of every pixel
  double rms = 0.0;         // root mean square of (a - b)
  double psnr = 0.0;        // 20 log10(1 / rms); +inf when identical
  long long failCount = 0;  // pixels with any channel's |a - b| > threshold
  double failPercent = 0.0;
  double threshold = 0.0;
  int worstX = 0, worstY = 0, worstChannel = 0;
  std::string toJson() const;
  std::string toText() const;
};

// Throws InputError when the sizes differ.
CompareMetrics compareImages(const ImageF& a, const ImageF& b, double threshold,
                             const std::string& nameA = "A", const std::string& nameB = "B");

// Per-pixel max |a - b| over RGB and A mapped to a black-blue-red-yellow-white ramp; `fullScale`
// is the difference shown as white (0: the largest difference in the image).
ImageF differenceHeatmap(const ImageF& a, const ImageF& b, double fullScale = 0.0);

}  // namespace moire
