#pragma once
// Plans both renderers make before they rasterize a frame, written once so that the two paths
// cannot disagree on them: FSAA's k-times frame and the horizontal bands of a large frame.
#include <cstdint>

#include "core/settings.hpp"

namespace moire {

// render.aa.method = fsaa renders the same view at k times the size with the settings of an
// MSAA frame (render.aa.samples, no post pass) and box-filters each k x k block into one output
// pixel. factor 1 and raster == the input for every other method.
struct FsaaPlan {
  int factor = 1;
  RenderSettings raster;  // what is rasterized: the k-times frame under FSAA
  bool active() const { return factor > 1; }
};
FsaaPlan planFsaa(const RenderSettings& s);

// A frame rendered in horizontal bands of `rows` rows (the last one may be shorter), each band
// starting on a multiple of `align` rows. `count` bands cover the frame's height.
struct BandPlan {
  uint32_t rows = 0;
  uint32_t count = 0;
};
// The most rows whose targets (bytesPerRow each) fit `budget` bytes (at least one row), evened
// out over the bands, then rounded down to a multiple of `align` (at least `align`). `align`
// keeps a band's 2x2 derivative quads the full frame's (even rows, spec "Derivative Operations")
// and FSAA's k x k blocks whole.
BandPlan planBands(uint32_t height, uint64_t bytesPerRow, uint64_t budget, uint32_t align);

}  // namespace moire
