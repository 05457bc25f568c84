// Geometry AA parity (issue 5): FSAA and sample-rate shading on lavapipe against the CPU
// reference, in linear float. Gates from ../shared/REFERENCE-NOTES.md ("MSAA 4x, standard
// positions: interior 1 step; edge pixels within one sample's worth of contrast + 1"); both paths
// snap to 1/256 px with the same fill rule and the same sample positions, so coverage agrees and
// the texture filtering tolerance (4 steps, lavapipe's 8-bit bilinear weights) dominates.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;
constexpr ParityGate kTexGate{4 * kStep, 0.0, 4 * kStep,
                              "textured: 4 steps (lavapipe 8-bit bilinear weights, sRGB decode "
                              "approximation); same coverage, so edges add nothing"};
constexpr ParityGate kExactGate{1e-5, 0.0, 1e-5, "untextured: same rule, float rounding only"};

double maxDiff(const ImageF& a, const ImageF& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

TEST(AaParity, FsaaBoxFilterAnyFactor) {
  for (int k : {2, 3}) {
    SCOPED_TRACE("fsaa_factor " + std::to_string(k));
    RenderSettings s = settingsFor(96, 72);
    s.aa.method = AaMethod::Fsaa;
    s.aa.fsaaFactor = k;
    const ParityResult r = expectParity(texturedQuadScene(), s, kTexGate);
    // The CPU FSAA image equals the CPU render at k times the size, box-filtered by hand.
    RenderSettings big = settingsFor(96 * k, 72 * k);
    const ImageF hi = cpuRenderer().render(texturedQuadScene(), big);
    double worst = 0.0;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x) {
        glm::vec4 sum(0.0f);
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) sum += hi.at(x * k + i, y * k + j);
        const glm::vec4 d = r.cpu.at(x, y) - sum / static_cast<float>(k * k);
        worst =
            std::max({worst, std::abs(double(d.r)), std::abs(double(d.g)), std::abs(double(d.b))});
      }
    EXPECT_LT(worst, 1e-5);
  }
}

TEST(AaParity, FsaaOnTheFanEdges) {
  const Scene scene = fanScene(64, 64, 31, 30, 12);
  RenderSettings s = settingsFor(64, 64, false);
  s.aa.method = AaMethod::Fsaa;
  s.aa.fsaaFactor = 4;
  const ParityResult r = expectParity(scene, s, kExactGate);
  // Edge pixels got intermediate values (the filter did something).
  RenderSettings plain = settingsFor(64, 64, false);
  EXPECT_GT(maxDiff(r.cpu, cpuRenderer().render(scene, plain)), 0.05);
}

// Sample-rate shading. Measured on lavapipe 22.3.6: with sampleShadingEnable and
// minSampleShading 1 the image equals once-per-pixel shading bit for bit, because inputs without
// the `sample` qualifier stay interpolated at the pixel centre there; the CPU reference shades at
// each sample's position (spec 28.5), so only the once-per-pixel cases are compared across paths
// until mesh.frag interpolates at gl_SampleID (issue 5, left).
TEST(AaParity, SampleRateShadingMsaa4) {
  const Scene scene = texturedQuadScene();
  RenderSettings s = settingsFor(96, 72);
  s.aa.samples = 4;
  const ParityResult once = expectParity(scene, s, kTexGate);
  s.aa.sampleShading = true;
  // ceil(4 * 0.25) = 1: once per pixel on both paths (lavapipe is all or nothing).
  s.aa.minSampleShading = 0.25f;
  const ParityResult quarter = expectParity(scene, s, kTexGate);
  EXPECT_LT(maxDiff(quarter.gpu, once.gpu), 1e-6);
  EXPECT_LT(maxDiff(quarter.cpu, once.cpu), 1e-6);
  // ceil(4 * 1) = 4: the reference shades every sample at its position, which changes interior
  // pixels of the magnified texture; lavapipe's image is unchanged (measured, see above).
  s.aa.minSampleShading = 1.0f;
  const ImageF cpuPer = cpuRenderer().render(scene, s);
  const ImageF gpuPer = gpuRenderer().render(scene, s);
  EXPECT_TRUE(takeValidationMessages().empty());
  EXPECT_GT(maxDiff(once.cpu, cpuPer), 0.02);
  EXPECT_LT(maxDiff(once.gpu, gpuPer), 1e-6);
  // Same coverage and resolve: the per-sample reference stays within the textured gate of
  // the once-per-pixel GPU image except where the texture varies inside a pixel.
  EXPECT_LT(maxDiff(cpuPer, gpuPer), 16 * kStep);
}

}  // namespace
}  // namespace moire::test
