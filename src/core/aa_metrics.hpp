#pragma once
// Measurements of geometry anti-aliasing (docs/techniques/msaa-and-sample-patterns.md), shared by
// the tests and `moire aa-quality`. Pure CPU.
#include "core/image.hpp"

namespace moire {

// The number of distinct intermediate grey levels in an image of white shapes on black: values
// of the first channel (linear coverage) strictly between 0 and 1, rounded to 1/128, that occur
// on at least `minPixels` pixels. A pattern whose samples lie on r distinct rows shows r - 1
// levels along a near-horizontal edge; a level seen on fewer pixels (where the edge happens to
// pass between two samples of one row) is not counted.
int edgeGreyLevels(const ImageF& image, int minPixels = 3);

// Peak signal-to-noise ratio in dB of `test` against `reference` over RGB, peak 1 (linear,
// clamped to [0, 1]); infinity when they are equal. Sizes must match.
double psnrRgb(const ImageF& test, const ImageF& reference);

}  // namespace moire
