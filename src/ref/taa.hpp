#pragma once
// The CPU reference's temporal AA resolve (docs/techniques/taa.md), written independently of
// shaders/taa_motion.comp and taa_resolve.comp: per pixel, the motion of its centre from the
// depth and the matrices of core/taa.hpp, the disocclusion test against the previous depth, the
// history fetched with a Catmull-Rom filter, clamped or variance-clipped to the current 3x3
// neighbourhood (RGB or YCoCg), and blended with weight alpha. The history (the last output and
// depth) stays in this object between frames.
#include "core/image.hpp"
#include "core/taa.hpp"

namespace moire::ref {

class TaaHistory {
 public:
  // `color`: the jittered frame (linear RGBA); `depth`: its depth buffer in red (1: nothing
  // drawn). Returns the resolved frame, or the debug view p.settings.debug asks for (the
  // history is always the resolved frame).
  ImageF resolve(const ImageF& color, const ImageF& depth, const TaaParams& p);

 private:
  ImageF history_, prevDepth_;
};

}  // namespace moire::ref
