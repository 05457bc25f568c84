#pragma once
// The distortion heat map (render.debug): the per-triangle value both renderers paint,
// computed once on the CPU from param::measure (Sander et al. 2001, core/param_distortion.hpp)
// over a primitive's UV set, and the fixed colour ramp it is painted with (the ramp is written
// twice, shaders/include/mapping.glsl and src/ref/mapping.cpp; its stops are here).
#include <vector>

#include "core/mapping.hpp"
#include "core/scene.hpp"

namespace moire {

// Per triangle of `p` (indices 3t..3t+2): log2 of the metric `view` names -- angle Gamma/gamma,
// |log2| of the area ratio, Sander's L2 or Linf stretch (normalised over the primitive) -- so 0
// is ideal and 1 is a factor of 2; kDistortionInvalid for degenerate and flipped triangles.
// `texCoord` 0 or 1 picks TEXCOORD_0 / TEXCOORD_1. Empty for DebugView::None.
std::vector<float> distortionField(const Primitive& p, int texCoord, DebugView view);

// The ramp: x = clamp(value / kDistortionRampMax, 0, 1) runs through the four stops at x = 0,
// 1/3, 2/3, 1 piecewise linearly (blue = ideal, green 2^(2/3) = 1.59, yellow 2^(4/3) = 2.52, red
// >= 4 = two doublings); kDistortionInvalid paints magenta. The same ramp as `moire param stats
// --heatmap`.
constexpr float kDistortionRampMax = 2.0f;
constexpr float kDistortionInvalid = -1.0f;
constexpr float kDistortionRamp[4][3] = {
    {0.05f, 0.1f, 0.6f}, {0.1f, 0.7f, 0.2f}, {0.95f, 0.9f, 0.1f}, {0.85f, 0.05f, 0.05f}};

}  // namespace moire
