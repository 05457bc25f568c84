// The post-processing pass on the GPU path (shaders/post_prepare.frag, fxaa_detect.frag,
// fxaa.frag, post_overlay.comp) against the CPU reference (src/ref/post.cpp), both fed the SAME
// input image, plus the FXAA invariants on the GPU path itself. Gate from
// docs/CONVENTIONS.md: 2 steps for >= 99.5 % of pixels, the rest within the 3x3 input
// min/max.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <utility>

#include <gtest/gtest.h>

#include "core/post.hpp"
#include "gpu/gpu_renderer.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "ref/post.hpp"
#include "ref/post_test_images.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;

GpuRenderer& gpu() {
  return dynamic_cast<GpuRenderer&>(gpuRenderer());
}

void expectNoValidationMessages() {
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

bool within3x3(const ImageF& in, int x, int y, int c, float v, float eps) {
  float lo = 1e9f, hi = -1e9f;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const glm::vec4 p =
          in.at(std::clamp(x + dx, 0, in.width - 1), std::clamp(y + dy, 0, in.height - 1));
      lo = std::min(lo, p[c]);
      hi = std::max(hi, p[c]);
    }
  return v >= lo - eps && v <= hi + eps;
}

int changedPixels(const ImageF& a, const ImageF& b) {
  int n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    n += std::equal(a.pixels.begin() + static_cast<std::ptrdiff_t>(i),
                    a.pixels.begin() + static_cast<std::ptrdiff_t>(i + 4),
                    b.pixels.begin() + static_cast<std::ptrdiff_t>(i))
             ? 0
             : 1;
  return n;
}

// Linear-float comparison of GPU and CPU outputs of the same input. Why 2 steps: both paths do
// the same float arithmetic except lavapipe's bilinear weights, quantised to 8 bits
// (subTexelPrecisionBits), against ideal weights in the reference; a weight error of 1/512 of the
// local contrast moves a value by well under a step. Why 0.5 % beyond: the same weight error can
// flip a search-end comparison (|lumaEnd| >= gradient / 4) and move the end offset of a pixel by a
// search step; such a pixel still blends M with one neighbour, so it must stay in the 3x3 range.
// The debug view writes marker colours, not blends, so its pixels beyond the gate (edge
// classification flipped by the same weight error) are not held to the 3x3 range.
void expectPostParity(const ImageF& in, const PostSettings& s, const std::string& what,
                      bool rangeCheck = true) {
  const ImageF g = gpu().postProcess(in, s);
  const ImageF c = ref::postProcess(in, s);
  expectNoValidationMessages();
  ASSERT_EQ(g.width, c.width);
  int beyond = 0, outside = 0;
  double worst = 0.0;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      double d = 0.0;
      for (int k = 0; k < 4; ++k) d = std::max(d, std::abs(double(g.at(x, y)[k] - c.at(x, y)[k])));
      worst = std::max(worst, d);
      if (d > 2 * kStep) {
        ++beyond;
        for (int k = 0; k < 4 && rangeCheck; ++k)
          if (!within3x3(in, x, y, k, g.at(x, y)[k], 1e-5f)) ++outside;
      }
    }
  const double percent = 100.0 * beyond / (in.width * in.height);
  std::ostringstream line;
  line << what << ": worst " << worst / kStep << " steps, " << percent << " % beyond 2 steps";
  std::cout << "[post parity] " << line.str() << "\n";
  EXPECT_LE(percent, 0.5) << line.str();
  EXPECT_EQ(outside, 0) << line.str();
  if (::testing::Test::HasFailure()) {
    writeTestImage(g, "gpu.png");
    writeTestImage(c, "cpu.png");
  }
}

PostSettings fxaaSettings(int preset = 12, FxaaLuma luma = FxaaLuma::Alpha) {
  PostSettings s;
  s.method = PostMethod::Fxaa;
  s.fxaa.preset = preset;
  s.fxaa.luma = luma;
  return s;
}

TEST(PostParity, FxaaSameInputRandomShapes) {
  for (uint32_t seed : {1u, 2u})
    for (int preset : {10, 12, 29, 39})
      for (FxaaLuma l : {FxaaLuma::Alpha, FxaaLuma::Green})
        expectPostParity(randomShapesImage(160, 120, seed), fxaaSettings(preset, l),
                         "seed " + std::to_string(seed) + " preset " + std::to_string(preset) +
                             (l == FxaaLuma::Green ? " green" : " alpha"));
}

TEST(PostParity, FxaaSameInputParameters) {
  PostSettings s = fxaaSettings();
  s.fxaa.subpix = 1.0f;
  s.fxaa.edgeThreshold = 0.063f;
  s.fxaa.edgeThresholdMin = 0.0312f;
  expectPostParity(randomShapesImage(128, 96, 3), s, "subpix 1, thresholds 0.063 / 0.0312");
  s.fxaa.subpix = 0.0f;
  expectPostParity(randomShapesImage(128, 96, 3), s, "subpix 0");
}

// The input is a real render: the CPU reference's image of a textured cube.
TEST(PostParity, FxaaSameInputRenderedScene) {
  const ImageF in = cpuRenderer().render(multiTextureCubeScene(), settingsFor(200, 150));
  expectPostParity(in, fxaaSettings(), "cube render, preset 12");
  expectPostParity(in, fxaaSettings(39), "cube render, preset 39");
}

TEST(PostParity, DebugEdgesSameInput) {
  PostSettings s = fxaaSettings();
  s.fxaa.debugEdges = true;
  expectPostParity(randomShapesImage(96, 64, 4), s, "debug edges", false);
}

TEST(PostParity, OverlaySameInput) {
  PostSettings s = fxaaSettings();
  s.overlay = true;
  expectPostParity(randomShapesImage(96, 64, 5), s, "fxaa + overlay");
  PostSettings o;
  o.overlay = true;
  expectPostParity(randomShapesImage(96, 64, 5), o, "overlay alone");
}

TEST(PostGpu, FlatImageIsUnchanged) {
  const ImageF in(33, 17, glm::vec4(0.2f, 0.5f, 0.9f, 0.3f));
  for (int preset : {10, 39})
    EXPECT_EQ(changedPixels(gpu().postProcess(in, fxaaSettings(preset)), in), 0);
  expectNoValidationMessages();
}

// The GPU FXAA draws into the input image with the colour write mask RGB and leaves the pixels
// it does not change alone (src/gpu/post_pass.cpp): alpha must stay the input's at every pixel,
// blended or not, in the debug view too, and at an odd size (last row and column without a 2x2
// partner; the full-screen triangle must cover them).
TEST(PostGpu, AlphaPassesThroughAtOddSizes) {
  ImageF in = randomShapesImage(67, 33, 7);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      glm::vec4 c = in.at(x, y);
      c.a = static_cast<float>((x * 7 + y * 13) % 256) / 255.0f;
      in.set(x, y, c);
    }
  for (bool debug : {false, true}) {
    PostSettings s = fxaaSettings();
    s.fxaa.debugEdges = debug;
    const ImageF out = gpu().postProcess(in, s);
    int wrongAlpha = 0;
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x) wrongAlpha += out.at(x, y).a == in.at(x, y).a ? 0 : 1;
    EXPECT_EQ(wrongAlpha, 0) << (debug ? "debug view" : "fxaa");
    EXPECT_GT(changedPixels(out, in), 0) << "no pixel changed: the test would see no edge";
  }
  expectNoValidationMessages();
  expectPostParity(in, fxaaSettings(), "67x33, varying alpha");
}

// fxaa_detect.frag's two variants mark the same edge pixels: the cross shared across each 2x2
// quad with quad swaps (devices with fragment quad operations, lavapipe included) and the five
// fetches of devices without them (MOIRE_FXAA_QUAD=0 here). The outputs must be bit-identical:
// a swap returns its partner's value exactly, and both variants then run the same test. Odd
// sizes put helper invocations in the last column and row; both presets and both luma sources.
TEST(PostGpu, QuadSharedCrossMarksTheSamePixelsAsFiveFetches) {
  // Each renderer makes its FXAA passes on its first FXAA run: the shared one before the
  // variable is set, the other while it is.
  const ImageF first = randomShapesImage(8, 8, 1);
  (void)gpu().postProcess(first, fxaaSettings());
  ASSERT_EQ(::setenv("MOIRE_FXAA_QUAD", "0", 1), 0);
  GpuOptions o;
  o.validation = true;
  GpuRenderer fiveFetches{o};
  (void)fiveFetches.postProcess(first, fxaaSettings());
  ::unsetenv("MOIRE_FXAA_QUAD");
  for (const auto& [w, h] : {std::pair{67, 33}, std::pair{160, 120}, std::pair{1, 1}})
    for (int preset : {12, 39})
      for (FxaaLuma l : {FxaaLuma::Alpha, FxaaLuma::Green}) {
        const ImageF in = randomShapesImage(w, h, static_cast<uint32_t>(w + preset));
        const PostSettings s = fxaaSettings(preset, l);
        const ImageF quad = gpu().postProcess(in, s), five = fiveFetches.postProcess(in, s);
        EXPECT_EQ(quad.pixels, five.pixels) << w << "x" << h << " preset " << preset;
        if (w > 1) {
          EXPECT_GT(changedPixels(quad, in), 0) << "no edge: the test would see nothing";
        }
      }
  expectNoValidationMessages();
  for (const std::string& m : fiveFetches.validationMessages())
    ADD_FAILURE() << "validation: " << m;
}

TEST(PostGpu, ContrastBelowThresholdIsUnchanged) {
  // Encoded luma 0.50 vs 0.57: range 0.07 < max(0.0833, 0.166 * 0.57).
  const ImageF low = checkerImage(16, 16, 0.50f, 0.57f);
  EXPECT_EQ(changedPixels(gpu().postProcess(low, fxaaSettings()), low), 0);
  const ImageF high = checkerImage(16, 16, 0.40f, 0.60f);
  EXPECT_GT(changedPixels(gpu().postProcess(high, fxaaSettings()), high), 0);
  expectNoValidationMessages();
}

TEST(PostGpu, VerticalEdgeBlendsOnlyInANarrowBand) {
  const ImageF in = verticalEdgeImage(32, 24, 16);
  const ImageF out = gpu().postProcess(in, fxaaSettings());
  int blended = 0;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const bool same = out.at(x, y) == in.at(x, y);
      if (x == 15 || x == 16)
        blended += same ? 0 : 1;
      else
        EXPECT_TRUE(same) << x << "," << y;
    }
  EXPECT_GT(blended, 0);
  expectNoValidationMessages();
}

TEST(PostGpu, OutputStaysInside3x3InputRange) {
  const ImageF in = randomShapesImage(128, 96, 9);
  PostSettings s = fxaaSettings();
  s.fxaa.subpix = 1.0f;
  const ImageF out = gpu().postProcess(in, s);
  EXPECT_GT(changedPixels(out, in), 0);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 4; ++c)
        EXPECT_TRUE(within3x3(in, x, y, c, out.at(x, y)[c], 1e-5f)) << x << "," << y << " " << c;
  expectNoValidationMessages();
}

TEST(PostGpu, OverlayIsExactAfterFxaa) {
  const ImageF in = randomShapesImage(96, 40, 11);
  PostSettings s = fxaaSettings();
  s.overlay = true;
  const ImageF out = gpu().postProcess(in, s);
  const HudLayout l = hudLayout(postLabel(s));
  int text = 0;
  for (int y = l.y; y < l.y + l.h; ++y)
    for (int x = l.x; x < l.x + l.w; ++x) {
      const glm::vec4 p = out.at(x, y);
      EXPECT_TRUE(p == kHudBackground || p == kHudText) << x << "," << y;
      text += p == kHudText ? 1 : 0;
    }
  EXPECT_GT(text, 0);
  // 'F' of "FXAA 12": a full top row of five font pixels (scale 2), then the gap.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(out.at(l.textX + i, l.textY), kHudText) << i;
  EXPECT_EQ(out.at(l.textX + 10, l.textY), kHudBackground);
  expectNoValidationMessages();
}

// The hook in GpuRenderer::render / the CPU renderer: render.post runs on the renderer's own
// output, and method none leaves render() exactly as before.
TEST(PostGpu, RenderRunsThePassOnItsOutput) {
  const Scene scene = multiTextureCubeScene();
  RenderSettings plain = settingsFor(160, 120);
  RenderSettings withPost = plain;
  withPost.post = fxaaSettings();
  withPost.post.overlay = true;
  const ImageF base = gpuRenderer().render(scene, plain);
  const ImageF post = gpuRenderer().render(scene, withPost);
  EXPECT_EQ(changedPixels(post, gpu().postProcess(base, withPost.post)), 0);
  EXPECT_GT(changedPixels(post, base), 0);
  const ImageF cpuBase = cpuRenderer().render(scene, plain);
  const ImageF cpuPost = cpuRenderer().render(scene, withPost);
  EXPECT_EQ(changedPixels(cpuPost, ref::postProcess(cpuBase, withPost.post)), 0);
  expectNoValidationMessages();
}

}  // namespace
}  // namespace moire::test
