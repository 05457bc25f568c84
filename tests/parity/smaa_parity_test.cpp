// SMAA 1x on the GPU path (shaders/smaa_*.comp) against the CPU reference (src/ref/smaa.cpp),
// both fed the SAME input image, compared pass by pass, plus SMAA's invariants on the GPU path.
//
// Gates and why:
// - Edges: exact. Both paths quantise to 8-bit sRGB levels by counting the same table of level
//   midpoints (core/smaa.hpp smaaLevelThresholds) and compare integer differences, so no float
//   encode difference can move an edge — checked on raw renders and on values placed at and one
//   ulp either side of every midpoint.
// - Weights: exact. Identical edges give identical searches (integer positions, the same search
//   table) and the weight is an area-table texel read by index on both paths.
// - Final image: 1e-5 absolute in linear float. The blend is three lerps and a normalisation in
//   float; the GPU may contract a multiply-add (FMA) where the reference (-ffp-contract=off) does
//   not, a few ulps of values <= 1. That is far inside the FXAA gate of docs/CONVENTIONS.md (2
//   steps for 99.5 %), which this test therefore also meets.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/post.hpp"
#include "core/smaa.hpp"
#include "gpu/gpu_renderer.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "ref/post.hpp"
#include "ref/post_test_images.hpp"
#include "ref/smaa.hpp"

namespace moire::test {
namespace {

GpuRenderer& gpu() {
  return dynamic_cast<GpuRenderer&>(gpuRenderer());
}

void expectNoValidationMessages() {
  for (const std::string& m : takeValidationMessages()) ADD_FAILURE() << "validation: " << m;
}

// The image as an RGBA8_SRGB target would hold it: every channel on an 8-bit sRGB level.
ImageF onSrgbLevels(ImageF img) {
  for (size_t i = 0; i < img.pixels.size(); ++i)
    if (i % 4 != 3)
      img.pixels[i] = srgbToLinear(
          std::floor(linearToSrgb(std::clamp(img.pixels[i], 0.0f, 1.0f)) * 255.0f + 0.5f) / 255.0f);
  return img;
}

PostSettings smaaSettings(SmaaPreset p = SmaaPreset::High, SmaaEdgeMode m = SmaaEdgeMode::Luma) {
  PostSettings s;
  s.method = PostMethod::Smaa;
  s.smaa.preset = p;
  s.smaa.edgeMode = m;
  return s;
}

int countDiff(const ImageF& a, const ImageF& b, double tol, double* worst) {
  int n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) {
    double d = 0.0;
    for (size_t k = 0; k < 4; ++k)
      d = std::max(d, std::abs(double(a.pixels[i + k]) - double(b.pixels[i + k])));
    if (worst) *worst = std::max(*worst, d);
    n += d > tol ? 1 : 0;
  }
  return n;
}

int nonZero(const ImageF& a) {
  int n = 0;
  for (size_t i = 0; i < a.pixels.size(); i += 4)
    n += (a.pixels[i] + a.pixels[i + 1] + a.pixels[i + 2] + a.pixels[i + 3]) != 0.0f ? 1 : 0;
  return n;
}

void expectSmaaParity(const ImageF& in, const PostSettings& s, const std::string& what,
                      const ImageF* depth = nullptr) {
  SmaaPassImages g;
  const ImageF gOut = gpu().postProcess(in, s, depth, &g);
  expectNoValidationMessages();
  const ImageF cEdges = ref::smaaEdges(in, s.smaa, depth);
  const ImageF cWeights = ref::smaaWeights(cEdges, s.smaa);
  const ImageF cOut = ref::postProcess(in, s, depth);
  double wEdges = 0, wWeights = 0, wOut = 0;
  const int dEdges = countDiff(g.edges, cEdges, 0.0, &wEdges);
  const int dWeights = countDiff(g.weights, cWeights, 0.0, &wWeights);
  const int dOut = countDiff(gOut, cOut, 1e-5, &wOut);
  std::ostringstream line;
  line << what << ": " << nonZero(cEdges) << " edge pixels, " << nonZero(cWeights)
       << " weighted; differing edges " << dEdges << ", weights " << dWeights << " (worst "
       << wWeights << "), final beyond 1e-5 " << dOut << " (worst " << wOut << ")";
  std::cout << "[smaa parity] " << line.str() << "\n";
  EXPECT_GT(nonZero(cEdges), 0) << line.str();  // the input has edges to find
  EXPECT_EQ(dEdges, 0) << line.str();
  EXPECT_EQ(dWeights, 0) << line.str();
  EXPECT_EQ(dOut, 0) << line.str();
  if (::testing::Test::HasFailure()) {
    writeTestImage(gOut, "smaa_gpu.png");
    writeTestImage(cOut, "smaa_cpu.png");
  }
}

TEST(SmaaParity, SameInputRandomShapesEveryPresetAndMode) {
  for (uint32_t seed : {1u, 2u})
    for (SmaaPreset p : {SmaaPreset::Low, SmaaPreset::Medium, SmaaPreset::High, SmaaPreset::Ultra})
      for (SmaaEdgeMode m : {SmaaEdgeMode::Luma, SmaaEdgeMode::Color})
        expectSmaaParity(onSrgbLevels(randomShapesImage(160, 120, seed)), smaaSettings(p, m),
                         "seed " + std::to_string(seed) + " preset " +
                             std::to_string(static_cast<int>(p)) +
                             (m == SmaaEdgeMode::Color ? " color" : " luma"));
}

TEST(SmaaParity, SameInputRenderedScene) {
  // The raw float render, not on 8-bit levels.
  const ImageF in = cpuRenderer().render(multiTextureCubeScene(), settingsFor(200, 150));
  expectSmaaParity(in, smaaSettings(SmaaPreset::High), "cube render, high");
  expectSmaaParity(in, smaaSettings(SmaaPreset::Ultra, SmaaEdgeMode::Color),
                   "cube render, ultra color");
}

TEST(SmaaParity, SameInputAtLevelMidpoints) {
  // Columns alternate between values at, just below and just above each level midpoint: where a
  // float sRGB encode could round either way. Rows shift the pattern so both edge kinds occur.
  const std::vector<float>& t = smaaLevelThresholds();
  ImageF in(96, 96);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const size_t k = static_cast<size_t>((x * 7 + y * 13) % 255);
      const int which = (x + 2 * y) % 3;
      const float v = which == 0   ? t[k]
                      : which == 1 ? std::nextafter(t[k], 0.0f)
                                   : std::nextafter(t[k], 1.0f);
      in.set(x, y, glm::vec4(v, t[(k + 40) % 255], v, 1.0f));
    }
  expectSmaaParity(in, smaaSettings(SmaaPreset::Ultra), "level midpoints, luma");
  expectSmaaParity(in, smaaSettings(SmaaPreset::Ultra, SmaaEdgeMode::Color),
                   "level midpoints, colour");
}

TEST(SmaaParity, SameInputOverridesAndLongLines) {
  // Near-horizontal staircases with runs longer than LOW's 4 steps (8 pixels) and shorter than
  // ULTRA's 32: the step limit decides the distances.
  const ImageF in = onSrgbLevels(slopeImage(200, 64, 10.0f, 1.0f / 23.0f));
  PostSettings s = smaaSettings(SmaaPreset::Low);
  expectSmaaParity(in, s, "slope 1/23, low");
  s.smaa.searchSteps = 32;
  s.smaa.threshold = 0.05f;
  expectSmaaParity(in, s, "slope 1/23, low with 32 steps, threshold 0.05");
}

TEST(SmaaParity, SameInputNearDiagonalEdges) {
  // Staircases near 45 degrees, both ways round: the diagonal patterns of HIGH and ULTRA engage
  // (their weights differ from the same preset with diagonals off, on both paths alike).
  for (float slope : {0.9f, 1.1f})
    for (bool falling : {false, true}) {
      ImageF in = slopeImage(96, 96, falling ? 4.0f : 92.0f, falling ? slope : -slope);
      for (SmaaPreset p : {SmaaPreset::High, SmaaPreset::Ultra})
        expectSmaaParity(in, smaaSettings(p),
                         "slope " + std::to_string(falling ? slope : -slope) + " preset " +
                             std::to_string(static_cast<int>(p)));
      PostSettings off = smaaSettings(SmaaPreset::High);
      off.smaa.diagSteps = 0;
      SmaaPassImages on, noDiag;
      gpu().postProcess(in, smaaSettings(SmaaPreset::High), nullptr, &on);
      gpu().postProcess(in, off, nullptr, &noDiag);
      EXPECT_NE(on.weights.pixels, noDiag.weights.pixels) << "diagonal patterns found nothing";
    }
  expectNoValidationMessages();
}

TEST(SmaaParity, SameInputDepthEdges) {
  // Depth: a ramp with a step, so depth edges differ from the colour's edges.
  const ImageF color = onSrgbLevels(randomShapesImage(96, 64, 7));
  ImageF depth(96, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 96; ++x)
      depth.set(x, y, glm::vec4(x < 40 + y / 3 ? 0.2f + 0.001f * x : 0.8f, 0.0f, 0.0f, 1.0f));
  expectSmaaParity(color, smaaSettings(SmaaPreset::High, SmaaEdgeMode::Depth), "depth edges",
                   &depth);
}

TEST(SmaaParity, DebugEdgesAndOverlaySameInput) {
  PostSettings s = smaaSettings();
  s.smaa.debugEdges = true;
  s.overlay = true;
  const ImageF in = onSrgbLevels(randomShapesImage(96, 64, 4));
  double worst = 0;
  EXPECT_EQ(countDiff(gpu().postProcess(in, s), ref::postProcess(in, s), 0.0, &worst), 0);
  expectNoValidationMessages();
}

TEST(SmaaGpu, FlatAndLowContrastImagesAreUnchanged) {
  const ImageF flat(33, 17, glm::vec4(0.2f, 0.5f, 0.9f, 0.3f));
  double w = 0;
  EXPECT_EQ(countDiff(gpu().postProcess(flat, smaaSettings(SmaaPreset::Ultra)), flat, 0.0, &w), 0);
  // Encoded 0.50 vs 0.54: levels 128 and 138, a luma difference of 10 / 255 = 0.039 < ULTRA's
  // threshold 0.05: no edge anywhere.
  const ImageF low = checkerImage(16, 16, 0.50f, 0.54f);
  EXPECT_EQ(countDiff(gpu().postProcess(low, smaaSettings(SmaaPreset::Ultra)), low, 0.0, &w), 0);
  const ImageF high = verticalEdgeImage(16, 16, 8);
  EXPECT_EQ(countDiff(gpu().postProcess(high, smaaSettings(SmaaPreset::Ultra)), high, 0.0, &w), 0)
      << "a straight edge with no crossing ends is pattern 0: SMAA leaves it alone";
  expectNoValidationMessages();
}

TEST(SmaaGpu, OutputStaysInside3x3InputRange) {
  // Each pixel blends with at most its two neighbours on one axis, by weights in [0, 1].
  const ImageF in = randomShapesImage(128, 96, 9);
  for (SmaaPreset p : {SmaaPreset::Low, SmaaPreset::Ultra}) {
    const ImageF out = gpu().postProcess(in, smaaSettings(p, SmaaEdgeMode::Color));
    int changed = 0, outside = 0;
    for (int y = 0; y < in.height; ++y)
      for (int x = 0; x < in.width; ++x) {
        changed += out.at(x, y) == in.at(x, y) ? 0 : 1;
        for (int c = 0; c < 4; ++c) {
          float lo = 1e9f, hi = -1e9f;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const glm::vec4 q =
                  in.at(std::clamp(x + dx, 0, in.width - 1), std::clamp(y + dy, 0, in.height - 1));
              lo = std::min(lo, q[c]);
              hi = std::max(hi, q[c]);
            }
          outside += out.at(x, y)[c] < lo - 1e-6f || out.at(x, y)[c] > hi + 1e-6f ? 1 : 0;
        }
      }
    EXPECT_GT(changed, 100);
    EXPECT_EQ(outside, 0);
  }
  expectNoValidationMessages();
}

TEST(SmaaGpu, StaircaseIsBlendedOnlyNextToTheEdge) {
  const ImageF in = onSrgbLevels(slopeImage(96, 48, 8.0f, 0.25f));
  const ImageF out = gpu().postProcess(in, smaaSettings());
  int changed = 0;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x) {
      const float edgeY = 8.0f + 0.25f * (static_cast<float>(x) + 0.5f);
      const bool near = std::abs(static_cast<float>(y) + 0.5f - edgeY) < 2.0f;
      const bool same = out.at(x, y) == in.at(x, y);
      if (!near) {
        EXPECT_TRUE(same) << x << "," << y;
      }
      changed += same ? 0 : 1;
    }
  EXPECT_GT(changed, in.width / 2);
  expectNoValidationMessages();
}

}  // namespace
}  // namespace moire::test
