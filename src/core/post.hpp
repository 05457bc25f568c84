#pragma once
// Contracts of the post-processing pass shared by both paths (data, not algorithms): the FXAA
// quality presets' search step lengths, the HUD overlay's layout and its bitmap font. The FXAA
// and overlay algorithms themselves are written twice: shaders/fxaa.frag and src/ref/post.cpp.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "core/settings.hpp"

namespace moire {

// FXAA 3.11's FXAA_QUALITY__P0..P(PS-1) for a FXAA_QUALITY__PRESET (10..15, 20..29, 39): how far
// each search step along the edge moves, in pixels. Throws std::invalid_argument on other presets.
const std::vector<float>& fxaaPresetSteps(int preset);
// Every valid preset, ascending.
const std::vector<int>& fxaaPresets();

// The post input is the tone-mapped, sRGB-encoded image: clamp(linear, 0, 1) through the sRGB
// OETF (IEC 61966-2-1). Rec. 601 luma of that colour is FXAA 3.11's "luma in alpha".
inline constexpr float kLumaWeights[3] = {0.299f, 0.587f, 0.114f};

// Whether the pass does anything at all (otherwise the image is returned untouched).
inline bool postActive(const PostSettings& s) {
  return s.method != PostMethod::None || s.overlay;
}

// The text the HUD shows: "NONE", "FXAA 12", "FXAA 12 EDGES".
std::string postLabel(const PostSettings& s);

// A 5x7 bitmap font: 7 rows, bit 4 = leftmost of 5 columns. Characters outside the font draw as a
// filled cell, so a missing glyph is visible rather than silently blank.
inline constexpr int kGlyphW = 5, kGlyphH = 7, kGlyphAdvance = 6;
const std::array<uint8_t, kGlyphH>& glyphRows(char c);

// Where the HUD goes: an opaque rectangle at (x, y) of size w x h holding the text, whose glyph
// cells start at (textX, textY) and are `scale` image pixels per font pixel. Not clipped: pixels
// outside the image are simply not drawn.
struct HudLayout {
  int x = 0, y = 0, w = 0, h = 0;
  int textX = 0, textY = 0, scale = 2;
  std::string text;
};
HudLayout hudLayout(const std::string& text);
// Linear RGBA of the HUD's background and text (opaque: the composite is an exact overwrite).
inline constexpr glm::vec4 kHudBackground{0.0f, 0.0f, 0.0f, 1.0f};
inline constexpr glm::vec4 kHudText{1.0f, 1.0f, 1.0f, 1.0f};

}  // namespace moire
