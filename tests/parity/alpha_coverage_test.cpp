// Alpha to coverage (render.aa.alpha_to_coverage, docs/techniques/alpha-to-coverage.md): the GPU
// path (alphaToCoverageEnable) against the CPU reference's model of lavapipe's rule, and the
// implementation-independent bounds the conformance tests check.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr int kColumns = 16;  // alpha k / 15, k = 0..15, one texel each
constexpr int kTexelPx = 4;   // each texel covers 4 x 4 pixels
constexpr int kW = kColumns * kTexelPx, kH = 16;

// A white MASK quad over the whole image whose texture alpha steps from 0 to 1 left to right.
// NEAREST sampling with pixel centres never on a texel border: both paths see exactly k * 17 / 255
// (alpha is never sRGB-decoded), so the coverage count is a property of the rule alone.
Scene alphaStepScene() {
  Scene s;
  s.sourcePath = "procedural:alpha-steps";
  SamplerDesc smp;
  smp.magFilter = Filter::Nearest;
  smp.minFilter = Filter::Nearest;
  smp.mipmapMode = MipmapMode::Nearest;
  smp.maxLod = 0.25f;
  const int tex = addTexture(
      s,
      makeImage(
          kColumns, 1,
          [](int x, int) { return glm::u8vec4(255, 255, 255, static_cast<uint8_t>(x * 17)); },
          "alpha-steps"),
      smp, false);
  const int mat = addMaterial(s, tex, glm::vec4(1.0f), AlphaMode::Mask);
  addPixelCamera(s, kW, kH);
  addPrimitive(s, quad({-kW / 2.0f, -kH / 2.0f, 0}, {kW, 0, 0}, {0, kH, 0}, {1, 1}, mat));
  return s;
}

RenderSettings a2cSettings(int samples, bool a2c) {
  RenderSettings r = settingsFor(kW, kH, false);
  r.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  r.aa.samples = samples;
  r.aa.alphaToCoverage = a2c;
  return r;
}

constexpr double kStep = 1.0 / 255.0;
// Both paths apply the same rule to the same alpha, so the covered-sample count is equal; one
// 8-bit step of headroom for float rounding, far below the 1 / 4 a single sample moves the red.
constexpr ParityGate kA2cGate{kStep, 0.0, kStep,
                              "modelled rule (alpha > s / N), same alpha on both paths: 1 step"};

TEST(AlphaToCoverage, Msaa4CountsAsModelledAndWithinTheCtsBounds) {
  const Scene scene = alphaStepScene();
  const ParityResult r = expectParity(scene, a2cSettings(4, true), kA2cGate);
  for (int k = 0; k < kColumns; ++k) {
    SCOPED_TRACE("alpha " + std::to_string(k) + "/15");
    const double alpha = k / 15.0;
    // The modelled rule: samples s = 0..3 with alpha > s / 4, i.e. ceil(4 alpha) of them.
    const double expectCount = std::ceil(alpha * 4.0 - 1e-9);
    for (int y = 0; y < kH; ++y)
      for (int x = k * kTexelPx; x < (k + 1) * kTexelPx; ++x) {
        const float red = r.gpu.at(x, y).r;  // white where covered, black background
        ASSERT_NEAR(red, expectCount / 4.0, 1e-5) << "pixel " << x << "," << y;
        // CTS-style bounds, whatever the rule: alpha 1 -> fully covered, alpha 0 -> nothing,
        // in between within one sample of proportional.
        if (k == kColumns - 1) {
          EXPECT_GT(red, 0.99f);
        }
        if (k == 0) {
          EXPECT_LT(red, 0.01f);
        }
        EXPECT_LE(std::abs(red - alpha), 0.25 + 1e-5);
      }
  }
}

TEST(AlphaToCoverage, MsaaAloneKeepsTheHardCutoff) {
  // Without a2c MSAA does nothing for the discard: two levels only (0 below the cutoff, 1 above).
  const ParityResult r = expectParity(alphaStepScene(), a2cSettings(4, false), kA2cGate);
  for (int k = 0; k < kColumns; ++k)
    EXPECT_FLOAT_EQ(r.gpu.at(k * kTexelPx, 0).r, k / 15.0 < 0.5 ? 0.0f : 1.0f) << k;
}

TEST(AlphaToCoverage, OneSampleIsTheAlphaTest) {
  // a2c needs more than one sample; with one the image is the plain alpha test on both paths.
  const Scene scene = alphaStepScene();
  const ParityResult on = expectParity(scene, a2cSettings(1, true), kA2cGate);
  const ImageF off = cpuRenderer().render(scene, a2cSettings(1, false));
  for (size_t i = 0; i < off.pixels.size(); ++i) ASSERT_EQ(on.gpu.pixels[i], off.pixels[i]) << i;
}

TEST(AlphaToCoverage, EmulatedLocationsRefuseIt) {
  RenderSettings s = a2cSettings(4, true);
  s.aa.pattern = SamplePattern::Rgss;
  s.aa.sampleLocations = SampleLocationsMode::Emulated;
  try {
    gpuRenderer().render(alphaStepScene(), s);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("render.aa.alpha_to_coverage"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace moire::test
