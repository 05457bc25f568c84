#include "core/frame_plan.hpp"

#include <algorithm>

namespace moire {

FsaaPlan planFsaa(const RenderSettings& s) {
  FsaaPlan p;
  p.raster = s;
  if (s.aa.method != AaMethod::Fsaa) return p;
  // FSAA the trivial way (the course's "full-scene anti-aliasing"): the same camera at k times
  // the resolution, so the same view; each output pixel is the mean of its k x k block.
  p.factor = s.aa.fsaaFactor;
  p.raster.width *= p.factor;
  p.raster.height *= p.factor;
  p.raster.aa.method = AaMethod::Msaa;
  p.raster.post = PostSettings{};
  return p;
}

BandPlan planBands(uint32_t height, uint64_t bytesPerRow, uint64_t budget, uint32_t align) {
  BandPlan b;
  if (height == 0) return b;
  align = std::max(align, 1u);
  const uint64_t fit = std::clamp<uint64_t>(budget / std::max<uint64_t>(bytesPerRow, 1), 1, height);
  const uint64_t bands = (height + fit - 1) / fit;
  const auto even = static_cast<uint32_t>((height + bands - 1) / bands);
  b.rows = std::max(align, even / align * align);
  b.count = (height + b.rows - 1) / b.rows;
  return b;
}

}  // namespace moire
