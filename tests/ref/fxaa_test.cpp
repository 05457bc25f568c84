// FXAA and overlay of the CPU reference (src/ref/post.cpp): the invariants the algorithm promises
// (Lottes, "FXAA 3.11"), checked against values computed here by hand, never by the code under
// test. The same invariants run on the GPU path in tests/parity/post_parity_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/post.hpp"
#include "ref/post.hpp"
#include "ref/post_test_images.hpp"
#include "ref/supersample.hpp"

namespace moire {
namespace {

using test::checkerImage;
using test::randomShapesImage;
using test::slopeImage;
using test::verticalEdgeImage;

FxaaSettings defaults() {
  return FxaaSettings{};
}

bool samePixel(const ImageF& a, const ImageF& b, int x, int y) {
  const glm::vec4 p = a.at(x, y), q = b.at(x, y);
  return p.r == q.r && p.g == q.g && p.b == q.b && p.a == q.a;
}

int changedPixels(const ImageF& a, const ImageF& b) {
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) n += samePixel(a, b, x, y) ? 0 : 1;
  return n;
}

TEST(RefFxaa, PresetStepsMatchFxaa311) {
  // FXAA 3.11 "QUALITY - PRESETS" (docs/CONVENTIONS.md: preset 12 is 1, 1.5, 2, 4, 12; 39 has 12).
  EXPECT_EQ(fxaaPresetSteps(12), (std::vector<float>{1.0f, 1.5f, 2.0f, 4.0f, 12.0f}));
  EXPECT_EQ(fxaaPresetSteps(10), (std::vector<float>{1.5f, 3.0f, 12.0f}));
  EXPECT_EQ(fxaaPresetSteps(39).size(), 12u);
  EXPECT_EQ(fxaaPresetSteps(29).size(), 12u);
  EXPECT_EQ(fxaaPresetSteps(20).size(), 3u);
  EXPECT_EQ(fxaaPresets().size(), 17u);
  EXPECT_THROW(fxaaPresetSteps(16), std::invalid_argument);
}

TEST(RefFxaa, FlatImageIsUnchanged) {
  for (const glm::vec4 c : {glm::vec4(0.0f), glm::vec4(1.0f), glm::vec4(0.2f, 0.5f, 0.9f, 0.3f)}) {
    const ImageF in(17, 9, c);
    for (int preset : {10, 12, 29, 39})
      for (FxaaLuma l : {FxaaLuma::Alpha, FxaaLuma::Green}) {
        FxaaSettings s;
        s.preset = preset;
        s.luma = l;
        EXPECT_EQ(changedPixels(ref::fxaa(in, s), in), 0) << "preset " << preset;
      }
  }
}

TEST(RefFxaa, ContrastBelowThresholdIsUnchanged) {
  // Encoded luma 0.50 vs 0.57: range 0.07 < max(0.0833, 0.166 * 0.57 = 0.095).
  const ImageF low = checkerImage(16, 16, 0.50f, 0.57f);
  EXPECT_EQ(changedPixels(ref::fxaa(low, defaults()), low), 0);
  // And the threshold is live: a range of 0.2 on the same pattern is processed.
  const ImageF high = checkerImage(16, 16, 0.40f, 0.60f);
  EXPECT_GT(changedPixels(ref::fxaa(high, defaults()), high), 0);
  // edge_threshold_min alone decides in the dark: 0.02 vs 0.09 (range 0.07 < 0.0833).
  const ImageF dark = checkerImage(16, 16, 0.02f, 0.09f);
  EXPECT_EQ(changedPixels(ref::fxaa(dark, defaults()), dark), 0);
  FxaaSettings lower;
  lower.edgeThresholdMin = 0.05f;
  EXPECT_GT(changedPixels(ref::fxaa(dark, lower), dark), 0);
}

TEST(RefFxaa, VerticalEdgeBlendsOnlyInANarrowBand) {
  const ImageF in = verticalEdgeImage(32, 24, 16);
  for (int preset : {10, 12, 39}) {
    FxaaSettings s;
    s.preset = preset;
    const ImageF out = ref::fxaa(in, s);
    int blended = 0;
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x) {
        if (x == 15 || x == 16) {
          blended += samePixel(out, in, x, y) ? 0 : 1;
          // Blended towards the other side, never past the middle.
          const float v = out.at(x, y).g;
          EXPECT_TRUE(x == 15 ? v >= 0.0f && v < 0.5f : v > 0.5f && v <= 1.0f) << x << "," << y;
        } else {
          EXPECT_TRUE(samePixel(out, in, x, y)) << "preset " << preset << " at " << x << "," << y;
        }
      }
    EXPECT_GT(blended, 0) << "preset " << preset;
  }
}

TEST(RefFxaa, OutputStaysInside3x3InputRange) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    const ImageF in = randomShapesImage(64, 48, seed);
    for (FxaaLuma l : {FxaaLuma::Alpha, FxaaLuma::Green}) {
      FxaaSettings s;
      s.luma = l;
      s.subpix = 1.0f;
      const ImageF out = ref::fxaa(in, s);
      EXPECT_GT(changedPixels(out, in), 0);
      for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x)
          for (int c = 0; c < 4; ++c) {
            float lo = 1e9f, hi = -1e9f;
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const glm::vec4 p = in.at(std::clamp(x + dx, 0, in.width - 1),
                                          std::clamp(y + dy, 0, in.height - 1));
                lo = std::min(lo, p[c]);
                hi = std::max(hi, p[c]);
              }
            // 1e-5: the sRGB encode/decode round trip of a fetched value.
            const float v = out.at(x, y)[c];
            EXPECT_TRUE(v >= lo - 1e-5f && v <= hi + 1e-5f)
                << "seed " << seed << " at " << x << "," << y << " channel " << c << ": " << v
                << " outside [" << lo << ", " << hi << "]";
          }
    }
  }
}

TEST(RefFxaa, AlphaPassesThrough) {
  ImageF in = randomShapesImage(32, 32, 7);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      glm::vec4 p = in.at(x, y);
      p.a = static_cast<float>((x * 7 + y * 3) % 11) / 10.0f;
      in.set(x, y, p);
    }
  const ImageF out = ref::fxaa(in, defaults());
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) EXPECT_EQ(out.at(x, y).a, in.at(x, y).a);
}

// Against the exact coverage of the half-plane (computed here by 64x64 point sampling per
// pixel), FXAA must reduce the error of the aliased staircase.
TEST(RefFxaa, ReducesErrorOfAShallowStaircase) {
  const int w = 64, h = 32;
  const float y0 = 10.0f, slope = 0.125f;
  const ImageF in = slopeImage(w, h, y0, slope);
  const ImageF out = ref::fxaa(in, defaults());
  double errIn = 0.0, errOut = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int covered = 0;
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
          const float px = static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / 64.0f;
          const float py = static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / 64.0f;
          covered += py > y0 + slope * px ? 1 : 0;
        }
      // The ideal in the space FXAA blends in: coverage of the sRGB-encoded colours 0 and 1.
      const float ideal = srgbToLinear(static_cast<float>(covered) / 4096.0f);
      errIn += std::abs(in.at(x, y).g - ideal);
      errOut += std::abs(out.at(x, y).g - ideal);
    }
  EXPECT_LT(errOut, 0.75 * errIn) << "input error " << errIn << ", FXAA error " << errOut;
}

TEST(RefFxaa, DebugModeMarksEdgePixelsAndDirection) {
  const ImageF in = verticalEdgeImage(32, 8, 16);
  FxaaSettings s;
  s.debugEdges = true;
  const ImageF out = ref::fxaa(in, s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 32; ++x) {
      const glm::vec4 p = out.at(x, y);
      if (x == 15) {  // steeper neighbour east: vertical edge, cyan (0, 1, 1)
        EXPECT_EQ(p, glm::vec4(0.0f, 1.0f, 1.0f, 1.0f)) << x << "," << y;
      } else if (x == 16) {  // steeper neighbour west: blue (0, 0.5 encoded, 1)
        EXPECT_NEAR(p.r, 0.0f, 1e-6f);
        EXPECT_NEAR(p.g, srgbToLinear(0.5f), 1e-6f);
        EXPECT_NEAR(p.b, 1.0f, 1e-6f);
      } else {  // not an edge: half the luma, as grey
        const float grey = srgbToLinear(0.5f * (x < 16 ? 0.0f : 1.0f));
        EXPECT_NEAR(p.g, grey, 1e-6f) << x << "," << y;
        EXPECT_EQ(p.r, p.g);
      }
    }
  // A horizontal edge is marked in the horizontal colours (gold / orange: red 1, blue 0).
  ImageF horiz(8, 16, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  for (int y = 8; y < 16; ++y)
    for (int x = 0; x < 8; ++x) horiz.set(x, y, glm::vec4(1.0f));
  const ImageF hout = ref::fxaa(horiz, s);
  EXPECT_EQ(hout.at(3, 7).r, 1.0f);
  EXPECT_EQ(hout.at(3, 7).b, 0.0f);
  EXPECT_EQ(hout.at(3, 8).r, 1.0f);
  EXPECT_EQ(hout.at(3, 8).b, 0.0f);
}

TEST(RefOverlay, IsCompositedAfterAaAndExact) {
  // A busy image under the HUD, so a blurred HUD could not be exact.
  const ImageF in = randomShapesImage(96, 40, 11);
  PostSettings s;
  s.method = PostMethod::Fxaa;
  s.overlay = true;
  const ImageF out = ref::postProcess(in, s);
  const HudLayout l = hudLayout("FXAA 12");
  ASSERT_EQ(postLabel(s), "FXAA 12");
  int text = 0;
  for (int y = l.y; y < l.y + l.h; ++y)
    for (int x = l.x; x < l.x + l.w; ++x) {
      const glm::vec4 p = out.at(x, y);
      EXPECT_TRUE(p == kHudBackground || p == kHudText) << x << "," << y;
      text += p == kHudText ? 1 : 0;
    }
  EXPECT_GT(text, 0);
  // 'F': the top row is five lit font pixels, then the one-pixel gap; scale 2.
  for (int c = 0; c < 5; ++c)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(out.at(l.textX + 2 * c + k, l.textY), kHudText) << c;
  EXPECT_EQ(out.at(l.textX + 10, l.textY), kHudBackground);
  // 'F' row 1: only the leftmost column.
  EXPECT_EQ(out.at(l.textX, l.textY + 2), kHudText);
  EXPECT_EQ(out.at(l.textX + 2, l.textY + 2), kHudBackground);
  // Outside the HUD the image is FXAA's alone.
  const ImageF aa = ref::fxaa(in, s.fxaa);
  for (int y = 0; y < in.height; ++y)
    for (int x = l.x + l.w; x < in.width; ++x) EXPECT_TRUE(samePixel(out, aa, x, y));
}

TEST(RefPost, NoneLeavesTheImageAlone) {
  const ImageF in = randomShapesImage(20, 20, 5);
  EXPECT_EQ(changedPixels(ref::postProcess(in, PostSettings{}), in), 0);
}

}  // namespace
}  // namespace moire

namespace moire {
namespace {

TEST(RefSupersample, BoxDownsampleAveragesBlocks) {
  ImageF big(4, 2);
  // Left 2x2 block: 0, 1, 2, 3 -> 1.5; right block: all 8 -> 8.
  big.set(0, 0, glm::vec4(0.0f));
  big.set(1, 0, glm::vec4(1.0f));
  big.set(0, 1, glm::vec4(2.0f));
  big.set(1, 1, glm::vec4(3.0f));
  for (int y = 0; y < 2; ++y)
    for (int x = 2; x < 4; ++x) big.set(x, y, glm::vec4(8.0f));
  const ImageF small = ref::boxDownsample(big, 2);
  ASSERT_EQ(small.width, 2);
  ASSERT_EQ(small.height, 1);
  EXPECT_EQ(small.at(0, 0), glm::vec4(1.5f));
  EXPECT_EQ(small.at(1, 0), glm::vec4(8.0f));
  EXPECT_THROW(ref::boxDownsample(big, 3), std::invalid_argument);
}

}  // namespace
}  // namespace moire
