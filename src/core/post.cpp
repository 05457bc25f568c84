#include "core/post.hpp"

#include <map>
#include <stdexcept>

namespace moire {

// FXAA 3.11 (Lottes 2011), "FXAA QUALITY - PRESETS": FXAA_QUALITY__PS steps with lengths P0..Pn.
// 1x: the low-quality dither family, 2x: medium, 39: extreme (no dither).
const std::vector<float>& fxaaPresetSteps(int preset) {
  static const std::map<int, std::vector<float>> kSteps = {
      {10, {1.5f, 3.0f, 12.0f}},
      {11, {1.0f, 1.5f, 3.0f, 12.0f}},
      {12, {1.0f, 1.5f, 2.0f, 4.0f, 12.0f}},
      {13, {1.0f, 1.5f, 2.0f, 2.0f, 4.0f, 12.0f}},
      {14, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 4.0f, 12.0f}},
      {15, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 12.0f}},
      {20, {1.5f, 2.0f, 8.0f}},
      {21, {1.0f, 1.5f, 2.0f, 8.0f}},
      {22, {1.0f, 1.5f, 2.0f, 2.0f, 8.0f}},
      {23, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 8.0f}},
      {24, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 3.0f, 8.0f}},
      {25, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
      {26, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
      {27, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
      {28, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
      {29, {1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
      {39, {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.5f, 2.0f, 2.0f, 2.0f, 2.0f, 4.0f, 8.0f}},
  };
  auto it = kSteps.find(preset);
  if (it == kSteps.end())
    throw std::invalid_argument("FXAA quality preset " + std::to_string(preset) +
                                " does not exist");
  return it->second;
}

const std::vector<int>& fxaaPresets() {
  static const std::vector<int> kPresets = {10, 11, 12, 13, 14, 15, 20, 21, 22,
                                            23, 24, 25, 26, 27, 28, 29, 39};
  return kPresets;
}

std::string postLabel(const PostSettings& s) {
  switch (s.method) {
    case PostMethod::None:
      return "NONE";
    case PostMethod::Fxaa:
      return "FXAA " + std::to_string(s.fxaa.preset) + (s.fxaa.debugEdges ? " EDGES" : "");
    case PostMethod::Smaa: {
      static const char* kPresets[] = {"LOW", "MEDIUM", "HIGH", "ULTRA"};
      return std::string("SMAA ") + kPresets[static_cast<int>(s.smaa.preset)] +
             (s.smaa.debugEdges ? " EDGES" : "");
    }
    case PostMethod::Taa:
      return "TAA";
  }
  return "?";
}

const std::array<uint8_t, kGlyphH>& glyphRows(char c) {
  static const std::map<char, std::array<uint8_t, kGlyphH>> kFont = {
      {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
      {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
      {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
      {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
      {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
      {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
      {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
      {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
      {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
      {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
      {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
      {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
      {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
      {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
      {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
      {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
      {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
      {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
      {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
      {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
      {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
      {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
      {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
      {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
      {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
  };
  static const std::array<uint8_t, kGlyphH> kMissing = {0x1F, 0x1F, 0x1F, 0x1F, 0x1F, 0x1F, 0x1F};
  auto it = kFont.find(c);
  return it == kFont.end() ? kMissing : it->second;
}

HudLayout hudLayout(const std::string& text) {
  HudLayout l;
  l.text = text;
  l.scale = 2;
  const int pad = 2 * l.scale;
  l.x = 4;
  l.y = 4;
  l.textX = l.x + pad;
  l.textY = l.y + pad;
  const int n = static_cast<int>(text.size());
  l.w = 2 * pad + (n > 0 ? (n * kGlyphAdvance - 1) * l.scale : 0);
  l.h = 2 * pad + kGlyphH * l.scale;
  return l;
}

}  // namespace moire
