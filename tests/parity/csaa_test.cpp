// CSAA / EQAA in the CPU reference (render.aa.method = csaa): N coverage samples sharing
// M < N stored colour/depth entries per pixel. Expected values come from the plain N-sample MSAA
// reference (the model must reduce to it wherever a pixel has at most M distinct surfaces) and
// from the dense ground truth, never from the CSAA code itself.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/aa_metrics.hpp"
#include "core/error.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"
#include "ref/cpu_renderer.hpp"

namespace moire::test {
namespace {

float pixelDiff(const ImageF& a, const ImageF& b, int x, int y) {
  const glm::vec4 d = glm::abs(a.at(x, y) - b.at(x, y));
  return std::max({d.r, d.g, d.b, d.a});
}

RenderSettings csaa(RenderSettings s, int coverage, int colors) {
  s.aa.method = AaMethod::Csaa;
  s.aa.samples = coverage;
  s.aa.colorSamples = colors;
  return s;
}

// The fan: 16 BLEND triangles meeting at the centre of pixel (31, 30). Away from the centre a
// pixel holds the background and at most two or three triangles, so 4 entries hold every
// surface and CSAA 16/4 must equal MSAA 16 there exactly; at the centre 16 triangles share the
// pixel, more than 4 entries can hold: coverage is lost there (the course's failure case).
TEST(Csaa, EqualsMsaaWhereEntriesSufficeAndFailsWhereTheyDoNot) {
  const Scene fan = fanScene(64, 64, 31, 30, 12);
  RenderSettings s = settingsFor(64, 64, false);
  s.aa.samples = 16;
  const ImageF msaa16 = cpuRenderer().render(fan, s);
  const ImageF csaa16x4 = cpuRenderer().render(fan, csaa(s, 16, 4));
  int far = 0, farDiffer = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (std::max(std::abs(x - 31), std::abs(y - 30)) <= 2) continue;
      ++far;
      farDiffer += pixelDiff(msaa16, csaa16x4, x, y) > 0.0f ? 1 : 0;
    }
  EXPECT_EQ(farDiffer, 0) << "of " << far << " pixels away from the fan's centre";
  // At the centre more surfaces than entries: the pixel differs from MSAA 16.
  EXPECT_GT(pixelDiff(msaa16, csaa16x4, 31, 30), 0.02f);
  // Enough entries (15 for 16 triangles + background at most 16 - 1 ... the centre pixel needs
  // one per sample): 16/15 at the centre is closer to MSAA 16 than 16/4.
  const ImageF csaa16x15 = cpuRenderer().render(fan, csaa(s, 16, 15));
  EXPECT_LT(pixelDiff(msaa16, csaa16x15, 31, 30), pixelDiff(msaa16, csaa16x4, 31, 30));
}

// On a plain edge (one opaque quad over the background: two surfaces per pixel) CSAA 16/2 keeps
// the 16-sample coverage with only two stored colours: it equals MSAA 16 and is closer to the
// ground truth than MSAA 4, which stores more colours.
TEST(Csaa, SixteenCoverageTwoColoursBeatsMsaa4OnAnEdge) {
  const Scene scene = texturedQuadScene();
  RenderSettings s = settingsFor(96, 72);
  const ImageF truth = renderAaGroundTruth(scene, s, 32);
  s.aa.samples = 4;
  const ImageF msaa4 = cpuRenderer().render(scene, s);
  s.aa.samples = 16;
  const ImageF msaa16 = cpuRenderer().render(scene, s);
  const ImageF c = cpuRenderer().render(scene, csaa(s, 16, 2));
  // Two triangles share the quad's diagonal: pixels there hold three surfaces, one more than
  // two entries; everywhere else CSAA 16/2 equals MSAA 16.
  int differ = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) differ += pixelDiff(msaa16, c, x, y) > 1e-6f ? 1 : 0;
  EXPECT_LT(differ, 96 * 72 / 50) << "pixels where CSAA 16/2 differs from MSAA 16";
  EXPECT_GT(psnrRgb(c, truth), psnrRgb(msaa4, truth));
}

TEST(Csaa, BadCountsAreInputErrors) {
  const Scene fan = fanScene(16, 16, 7, 7, 4);
  RenderSettings s = csaa(settingsFor(16, 16, false), 4, 4);
  EXPECT_THROW(cpuRenderer().render(fan, s), InputError);
  s.aa.colorSamples = 2;
  s.aa.sampleShading = true;
  EXPECT_THROW(cpuRenderer().render(fan, s), InputError);
  // The GPU path says it is CPU-only.
  s.aa.sampleShading = false;
  try {
    gpuRenderer().render(fan, s);
    ADD_FAILURE() << "the GPU path rendered csaa";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("CPU reference only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace moire::test
