#pragma once
// Sample positions inside a pixel for render.aa.pattern: the shared contract between the GPU path
// (VK_EXT_sample_locations or the per-sample-pass emulation) and the CPU reference, which both
// rasterize at exactly these positions. Pure CPU, no Vulkan.
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "core/settings.hpp"

namespace moire {

// Positions snap to 1/256 px (subPixelPrecisionBits = 8 and VK_EXT_sample_locations'
// sampleLocationSubPixelBits on common devices), so the emulation's projection offsets and the
// reference's fixed-point sample positions are exact.
inline constexpr int kSamplePositionBits = 8;

// The spec's "Standard sample locations" table (Rasterization > Multisampling) for 1, 2, 4, 8, 16.
const std::vector<glm::vec2>& standardPattern(int samples);

// The pattern's positions for `samples` samples, in [0, 1)^2 from the pixel's top-left corner,
// snapped to 1/256. Throws std::invalid_argument with a readable reason when the pattern cannot
// have that many samples (ordered_grid / rgss: a square count; queens8: 8; custom: as many
// positions as samples, each in [0, 1)).
std::vector<glm::vec2> samplePattern(SamplePattern p, int samples, uint32_t seed,
                                     const std::vector<glm::vec2>& custom = {});
std::vector<glm::vec2> samplePattern(const AaSettings& aa);

// Scene-file names in enum order.
const std::vector<std::string>& samplePatternNames();

// Distinct values of x and of y among the positions (an ordered n x n grid has n of each, so a
// near-horizontal edge sweeping it yields n - 1 intermediate coverage levels, a rotated grid N -
// 1).
int distinctRows(const std::vector<glm::vec2>& pos);

}  // namespace moire
