#pragma once
// Contracts of SMAA 1x (Jimenez, Echevarria, Sousa, Gutierrez, "SMAA: Enhanced Subpixel
// Morphological Antialiasing", Eurographics 2012) shared by both paths: the presets, the edge
// threshold in exact integer units, and the two lookup tables moire generates itself — the area
// table (coverage of the reconstructed silhouette per pixel, by end shape and distances) and the
// search table (how far the line runs inside the last two-pixel search block). The edge,
// weight and blending passes are written twice: shaders/smaa_*.comp and src/ref/smaa.cpp. Both
// read these tables, so a wrong table shows up in the table tests (tests/core), a wrong pass in
// parity.
#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "core/settings.hpp"

namespace moire {

// The SMAA presets (SMAA.hlsl "SMAA_PRESET_*", ../shared/REFERENCE-NOTES.md): threshold, max
// orthogonal search steps (each step covers two pixels) and max diagonal search steps.
struct SmaaPresetValues {
  float threshold;
  int searchSteps;
  int diagSteps;  // SMAA_MAX_SEARCH_STEPS_DIAG, for the record: moire has no diagonal patterns
};
SmaaPresetValues smaaPresetValues(SmaaPreset p);
// The settings with the preset's values filled in where no override was given.
SmaaPresetValues smaaEffective(const SmaaSettings& s);

// Largest max_search_steps accepted (ULTRA's 32): it sizes the area table.
inline constexpr int kSmaaMaxSearchSteps = 32;
// Largest distance in pixels from a pixel to either end of its line that the search can return:
// k full steps of two pixels and at most two more inside the last block (see smaaSearchTable).
inline constexpr int kSmaaMaxDistance = 2 * kSmaaMaxSearchSteps + 2;
inline constexpr int kSmaaAreaSide = kSmaaMaxDistance + 1;  // distances 0..kSmaaMaxDistance

// SMAA's local contrast adaptation factor (SMAA_LOCAL_CONTRAST_ADAPTATION_FACTOR 2.0): an edge is
// dropped when a neighbouring edge is more than this many times stronger.
inline constexpr int kSmaaLcaFactor = 2;

// Luma and colour differences are compared as integers so both paths decide every edge alike:
// the input is quantised to 8-bit sRGB levels (what an RGBA8_SRGB target holds), luma is
// 2126 R + 7152 G + 722 B on those levels (Rec. 709 weights, as SMAA.hlsl uses), so one level of
// luma or of a colour channel is kSmaaUnitsPerLevel units.
inline constexpr int kSmaaLumaWeights[3] = {2126, 7152, 722};
inline constexpr int kSmaaUnitsPerLevel = 10000;
// The 8-bit sRGB level of a linear value is the number of level midpoints at or below it:
// smaaLevelThresholds()[k] is the linear value of encoded (k + 0.5) / 255 (k = 0..254, rounded
// once to float, ascending). Both paths count against this one table rather than round their
// own sRGB encode, so a value within float error of a midpoint gets the same level on both.
const std::vector<float>& smaaLevelThresholds();

// The threshold (a fraction of full scale, SMAA_THRESHOLD) in those units, rounded to the
// nearest: an edge iff delta_units >= smaaThresholdUnits(t).
int smaaThresholdUnits(float threshold);
// Depth edges use SMAA_DEPTH_THRESHOLD = 0.1 * SMAA_THRESHOLD on the raw depth values.
inline float smaaDepthThreshold(float threshold) {
  return 0.1f * threshold;
}

// The crossing edges at one end of a line, from the two edge bits on either side of the line at
// that end: none, only on the far side (the neighbour's row or column), only on the near side
// (the row or column of the pixel that owns the edge), or both.
enum SmaaCrossing : int { kCrossNone = 0, kCrossFar = 1, kCrossNear = 2, kCrossBoth = 3 };

// The area table: for a line of length d1 + d2 + 1 pixels whose ends have crossings e1 (at the
// start: left or top) and e2 (at the end), the area of pixel d1 on each side of the line between
// the line and the reconstructed silhouette (MLAA, Reshetov 2009; SMAA section 3). x: the area on
// the near side (how much the pixel owning the edge takes from its neighbour across the line),
// y: the area on the far side (how much the neighbour takes from it). Row-major image of
// 4 * kSmaaAreaSide texels square, two floats per texel; smaaAreaTexel gives the texel.
struct SmaaTable {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // row-major, `channels` floats per texel
  float at(int x, int y, int c) const {
    return data[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
                    static_cast<size_t>(channels) +
                static_cast<size_t>(c)];
  }
};
const SmaaTable& smaaAreaTable();
struct SmaaTexel {
  int x, y;
};
inline SmaaTexel smaaAreaTexel(int e1, int e2, int d1, int d2) {
  return {e2 * kSmaaAreaSide + d2, e1 * kSmaaAreaSide + d1};
}
// The area for one pixel straight from the definition (the table is this, sampled): near and
// far side areas of pixel `d1` of a line with the given end crossings and distances.
void smaaArea(int e1, int e2, int d1, int d2, float& nearArea, float& farArea);

// The search table: 16 x 16 texels, four floats each, indexed by the edge bits of the two-pixel
// block a search step reads (x: the four "along" bits, y: the four "crossing" bits, see
// smaaSearchCode). x: how many of the block's two pixels continue the line for a search towards
// the start (left / up), y: the same towards the end (right / down); z, w: 1 when that search
// may step on by two more pixels. SMAA's search texture holds the same information for its
// bilinear "4 edges in one fetch" trick (SMAA section 3.1, the SearchTex generator).
const SmaaTable& smaaSearchTable();
// The block read by a search step along a line: pixels a (nearer the start) and b = a + 1 along
// the line, on the far row (f) and near row (n) across it. `along` bits: the line's own edge of
// a_f, b_f, a_n, b_n (bit 0..3); `cross` bits: the crossing edges at the start of a_f, b_f, a_n,
// b_n. For a horizontal line at the top of row y: along = top edges, cross = left edges, far row
// y - 1, near row y; for a vertical line the same transposed.
inline int smaaSearchCode(int aF, int bF, int aN, int bN) {
  return aF | (bF << 1) | (aN << 2) | (bN << 3);
}

// SMAA's intermediate images (edges, weights), read back for per-pass parity tests.
struct SmaaPassImages {
  ImageF edges, weights;
};

}  // namespace moire
