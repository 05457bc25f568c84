// render.texture.filter = ground_truth against a closed form: a quad filling an orthographic
// pixel camera maps each pixel's square affinely and axis-aligned onto a rectangle of texture
// space, and the box integral of a bilinear texture over a rectangle is separable (the bilinear
// interpolant is sum T_ij hat(s - i - 1/2) hat(t - j - 1/2), Vulkan spec "Texel Filtering", and a
// hat function's integral over an interval is piecewise quadratic). The map is a stand-in for a
// grazing floor: 0.4 texel per pixel across, up to 320.5 texels per pixel along (800:1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "parity/procedural.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/ground_truth.hpp"

namespace moire::test {
namespace {

constexpr int kW = 24, kH = 16, kTex = 64;
constexpr double kAcross = 0.4, kAlong = 320.5;            // texels per pixel along x and along y
constexpr double kLo = 20.0 / 255.0, kHi = 230.0 / 255.0;  // UNORM texels, stored linear

// Texel (i, j) of the one-texel checker, wrapped (REPEAT).
double texel(long i, long j) {
  const long a = ((i % kTex) + kTex) % kTex, b = ((j % kTex) + kTex) % kTex;
  return (a + b) % 2 ? kHi : kLo;
}

// The integral of hat(x - c) over [x0, x1], hat(d) = max(0, 1 - |d|).
double hatIntegral(double x0, double x1, double c) {
  auto prim = [](double d) {  // antiderivative of hat, 0 at -1
    if (d <= -1.0) return 0.0;
    if (d <= 0.0) return 0.5 * (d + 1.0) * (d + 1.0);
    if (d <= 1.0) return 1.0 - 0.5 * (1.0 - d) * (1.0 - d);
    return 1.0;
  };
  return prim(x1 - c) - prim(x0 - c);
}

// Mean of the bilinear texture over [s0, s1] x [t0, t1] in texels.
double exactMean(double s0, double s1, double t0, double t1) {
  double sum = 0.0;
  for (long j = static_cast<long>(std::floor(t0)) - 2; j <= static_cast<long>(std::ceil(t1)) + 1;
       ++j) {
    const double wt = hatIntegral(t0, t1, j + 0.5);
    if (wt == 0.0) continue;
    for (long i = static_cast<long>(std::floor(s0)) - 2; i <= static_cast<long>(std::ceil(s1)) + 1;
         ++i)
      sum += texel(i, j) * hatIntegral(s0, s1, i + 0.5) * wt;
  }
  return sum / ((s1 - s0) * (t1 - t0));
}

// Pixel (x, y)'s rectangle: u = x / W * scale.x, v = (H - y) / H * scale.y (the quad's v runs up).
struct Rect {
  double s0, s1, t0, t1;
};
// `below`: how far the quad reaches below the image, in pixels (its texture coordinates start
// there).
Rect pixelRect(int x, int y, double along, double below = 0.0) {
  return {x * kAcross, (x + 1) * kAcross, (kH - y - 1 + below) * along, (kH - y + below) * along};
}

// The quad reaches `below` px under the image and `above` px over it (0: it fills the image).
Scene floorStandIn(double along, double below = 0.0, double above = 0.0) {
  Scene s;
  s.sourcePath = "procedural:ground-truth-closed-form";
  SamplerDesc smp;  // linear, repeat
  const int tex =
      addTexture(s, checkerImage(kTex, kTex, {20, 20, 20, 255}, {230, 230, 230, 255}), smp, false);
  const int mat = addMaterial(s, tex);
  const double height = kH + below + above;
  const glm::vec2 uvScale(static_cast<float>(kAcross * kW / kTex),
                          static_cast<float>(along * height / kTex));
  addPrimitive(s, quad({-kW / 2.0f, static_cast<float>(-kH / 2.0 - below), 0}, {kW, 0, 0},
                       {0, static_cast<float>(height), 0}, uvScale, mat));
  addPixelCamera(s, kW, kH);
  return s;
}

// Along y: 320.5 texels per pixel (the far floor), 7.7 and 2.3 (the middle rows).
class GroundTruthClosedForm : public ::testing::TestWithParam<double> {};

TEST_P(GroundTruthClosedForm, ConvergesOnAGrazingMap) {
  const double along = GetParam();
  RenderSettings st = settingsFor(kW, kH, false);
  st.texture.filter = TextureFilter::GroundTruth;
  auto cpu = makeCpuRenderer();
  const ImageF img = cpu->render(floorStandIn(along), st);
  const auto err = groundTruthError(*cpu);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->pixels, kW * kH);
  double worst = 0.0, beyond3 = 0, sumD2 = 0.0, sumSe2 = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Rect r = pixelRect(x, y, along);
      const double exact = exactMean(r.s0, r.s1, r.t0, r.t1);
      const double d = std::abs(img.at(x, y).r - exact);
      const double se = err->perPixel[static_cast<size_t>(y * kW + x)];
      worst = std::max(worst, d);
      sumD2 += d * d;
      sumSe2 += se * se;
      // The reported standard error is honest: a Gaussian error is beyond 3 SE in 0.3 % of
      // pixels; the float image and the texel rounding add 1e-6.
      if (d > 3.0 * se + 1e-6) ++beyond3;
    }
  const double calibration = std::sqrt(sumD2 / sumSe2);  // RMS error / RMS reported error
  std::printf(
      "closed form, %g texels/px along y: worst error %.2e, reported standard error worst %.2e "
      "mean %.2e, %.0f lookups per pixel, %g pixels beyond 3 SE, RMS error / RMS SE %.2f\n",
      along, worst, err->worst, err->mean, static_cast<double>(err->samples) / err->pixels, beyond3,
      calibration);
  // The collapsed-strata estimate errs on the large side, but the refinement's stopping rule
  // keeps pixels whose estimate came out low: not more than 1.5x too small over the image.
  EXPECT_LT(calibration, 1.5);
  // 2e-3 linear is half a step of 255: far below the filters' errors it judges (>= 0.01 RMS).
  EXPECT_LT(worst, 2e-3) << "ground truth off the closed form";
  EXPECT_LE(beyond3, 0.01 * kW * kH) << "pixels beyond 3 reported standard errors";
  EXPECT_LE(err->worst, 2.0 * ref::kTruthTargetError);
}

INSTANTIATE_TEST_SUITE_P(GroundTruth, GroundTruthClosedForm, ::testing::Values(320.5, 7.7, 2.3));

// The integral is of the scene's plane, not of the rasterizer's: the quad's bottom and top
// vertices sit 0.49/256 px below a point of the 1/256 px grid (y grows down), so the snap moves
// both up by 1.9e-3 px, and at one texel per pixel with the rows' edges on texel centres (the
// texture's steepest place) that would move every pixel's mean by ~1.6e-3: a bias 4-5x the
// reported standard error (measured with the snapped vertices, as the first converged version
// had them: worst 1.66e-3, RMS error / RMS SE 4.4). Integrated over the unsnapped plane the
// error is noise (measured: worst 5.0e-4, 0.72).
TEST(GroundTruth, IntegratesTheUnsnappedPlane) {
  const double below = 0.5 + 0.49 / 256.0, above = 0.5 - 0.49 / 256.0;
  RenderSettings st = settingsFor(kW, kH, false);
  st.texture.filter = TextureFilter::GroundTruth;
  auto cpu = makeCpuRenderer();
  const ImageF img = cpu->render(floorStandIn(1.0, below, above), st);
  const auto err = groundTruthError(*cpu);
  ASSERT_TRUE(err.has_value());
  double sumD2 = 0.0, sumSe2 = 0.0, worst = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Rect r = pixelRect(x, y, 1.0, below);
      const double d = img.at(x, y).r - exactMean(r.s0, r.s1, r.t0, r.t1);
      const double se = err->perPixel[static_cast<size_t>(y * kW + x)];
      sumD2 += d * d;
      sumSe2 += se * se;
      worst = std::max(worst, std::abs(d));
    }
  const double calibration = std::sqrt(sumD2 / sumSe2);
  std::printf("unsnapped plane: worst error %.2e, RMS error / RMS SE %.2f\n", worst, calibration);
  EXPECT_LT(calibration, 1.5) << "the estimate is biased against the exact integral";
}

// The far-floor scene (320.5 texels per pixel along y) is one a regular 16 x 16 grid at 1/256 px
// positions (the former ground truth) gets wrong: the grid's step along y is 20.03 texels, 10
// checker periods and a bit, so its 16 rows see nearly one phase of the checker. Evaluated here on
// the closed form's own bilinear texture.
TEST(GroundTruth, TheSceneDefeatsARegularGrid) {
  auto bilinear = [](double s, double t) {
    const double a = s - 0.5, b = t - 0.5;
    const long i = static_cast<long>(std::floor(a)), j = static_cast<long>(std::floor(b));
    const double fa = a - i, fb = b - j;
    return (1 - fa) * (1 - fb) * texel(i, j) + fa * (1 - fb) * texel(i + 1, j) +
           (1 - fa) * fb * texel(i, j + 1) + fa * fb * texel(i + 1, j + 1);
  };
  double worst = 0.0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double sum = 0.0;
      for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i) {
          const double fx = x + (i * 16 + 8) / 256.0, fy = y + (j * 16 + 8) / 256.0;
          sum += bilinear(fx * kAcross, (kH - fy) * 320.5);
        }
      const Rect r = pixelRect(x, y, 320.5);
      worst = std::max(worst, std::abs(sum / 256.0 - exactMean(r.s0, r.s1, r.t0, r.t1)));
    }
  std::printf("regular 16 x 16 grid: worst error %.3f\n", worst);
  EXPECT_GT(worst, 0.05);
}

}  // namespace
}  // namespace moire::test
