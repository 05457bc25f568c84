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

// The SMAA presets (SMAA.hlsl "SMAA_PRESET_*", docs/CONVENTIONS.md): threshold, max
// orthogonal search steps (each step covers two pixels) and max diagonal search steps.
struct SmaaPresetValues {
  float threshold;
  int searchSteps;
  int diagSteps;  // SMAA_MAX_SEARCH_STEPS_DIAG: staircase cells searched each way, 0 = off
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
// Diagonal lines (HIGH, ULTRA): at most this many staircase cells either side of the pixel.
inline constexpr int kSmaaMaxDiagSteps = 16;
inline constexpr int kSmaaDiagSide = kSmaaMaxDiagSteps + 1;  // distances 0..16
// SMAA treats a staircase as a diagonal line from this many cells on ("d.x + d.y > 2").
inline constexpr int kSmaaMinDiagCells = 4;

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
// 4 * kSmaaAreaSide texels square, two floats per texel; smaaAreaTexel gives the texel. The
// diagonal areas (smaaDiagArea) sit to its right, 4 * kSmaaDiagSide square (smaaDiagAreaTexel),
// as SMAA's AreaTex holds its orthogonal and diagonal halves side by side.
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
inline SmaaTexel smaaDiagAreaTexel(int e1, int e2, int d1, int d2) {
  return {4 * kSmaaAreaSide + e2 * kSmaaDiagSide + d2, e1 * kSmaaDiagSide + d1};
}
// The area for one pixel straight from the definition (the table is this, sampled): near and
// far side areas of pixel `d1` of a line with the given end crossings and distances.
void smaaArea(int e1, int e2, int d1, int d2, float& nearArea, float& farArea);

// Diagonal lines (SMAA section 3.2, "diagonal patterns"; the geometry is moire's own): a
// staircase of cells, each with a top edge and a riser (its left edge for a line rising to the
// right, its right edge for one falling), d1 cells before the pixel and d2 after it. Seen with
// the line rising to the right in a frame where the pixel is the unit square [0, 1]^2 and cell k
// is [k, k + 1]^2, the staircase's own 45-degree line is v = u + 0.5; what lies beyond each end
// bends it: a flat continuation (a second tread: kDiagFlat) or a steep one (a second riser:
// kDiagSteep), unknown when neither, both, or the search stopped at its step limit (kDiagOpen).
// The reconstructed silhouette is the straight line through one reference point per end — the
// middle of the double tread or double riser beyond it, or the 45-degree line's point one cell
// out when the end is open — so a run between two flat ends has slope n / (n + 1), between two
// steep ends (n + 1) / n, and open ends keep 45 degrees. x: the area of the pixel on the far
// side of that line (what it takes from the pixel above it), y: the area of the pixel above on
// the near side (what that one takes from it).
enum SmaaDiagEnd : int { kDiagOpen = 0, kDiagFlat = 1, kDiagSteep = 2, kDiagBoth = 3 };
void smaaDiagArea(int e1, int e2, int d1, int d2, float& nearArea, float& farArea);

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

// Depth edges in scene renders (docs/techniques/smaa.md): whether render.post asks for the
// frame's depth, and what FSAA hands on — both paths use these.
inline bool smaaNeedsDepth(const PostSettings& p) {
  return p.method == PostMethod::Smaa && p.smaa.edgeMode == SmaaEdgeMode::Depth;
}

// FSAA renders k times larger; the depth of an output pixel is the depth of the top-left
// large pixel of its k x k block (sample 0 there). Decision: one real surface's depth, never a
// mean or min that lies on no surface and would put edges where no silhouette is.
ImageF smaaFsaaDepth(const ImageF& big, int k);

}  // namespace moire
