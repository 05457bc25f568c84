// Procedural textures (docs/techniques/procedural-textures.md): the GPU path on lavapipe against
// the CPU reference for each pattern, point-sampled and analytically prefiltered, on a grazing
// floor (the case the filter is for), plus object space and MSAA 4x with sample-rate shading.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/procedural_texture.hpp"
#include "parity/parity_harness.hpp"
#include "parity/procedural.hpp"

namespace moire::test {
namespace {

constexpr double kStep = 1.0 / 255.0;  // one 8-bit step, in linear units

ProceduralTexture pattern(ProceduralPattern p, ProceduralFilter f) {
  ProceduralTexture t;
  t.pattern = p;
  t.filter = f;
  t.scale = 1.0f;  // the quad's texture coordinate runs over 60 units: 60 cells
  t.colorA = glm::vec3(0.9f, 0.85f, 0.8f);
  t.colorB = glm::vec3(0.05f, 0.1f, 0.15f);
  return t;
}

// A y = 0 floor 400 units deep with texture coordinates over [0, 60]^2, receding to the horizon;
// no texture, so the pattern alone is the colour.
Scene floorScene(const ProceduralTexture& p) {
  Scene s;
  s.sourcePath = std::string("procedural:procedural-floor-") + toString(p.pattern);
  const int mat = addMaterial(s, -1);
  s.materials[static_cast<size_t>(mat)].procedural = p;
  addPrimitive(s, quad({-200, 0, 200}, {400, 0, 0}, {0, 0, -400}, {60, 60}, mat));
  return s;
}

RenderSettings floorSettings() {
  RenderSettings s = settingsFor(160, 120, false);
  s.camera.position = glm::vec3(0, 1.0f, 3.0f);
  s.camera.target = glm::vec3(0, 0.6f, -10.0f);
  return s;
}

// Continuous results (the filtered checker and stripes, both noises): the same float formulas on
// the same interpolated coordinate; what differs is the coordinate's rounding (GPU float plane
// equations vs the reference's barycentrics) and, through the fine derivatives' cancellation far
// away, the footprint width by up to ~1e-3 relative: 2 steps, none beyond 4.
constexpr ParityGate kContinuousGate{2 * kStep, 0.0, 4 * kStep,
                                     "continuous pattern: coordinate and derivative rounding, "
                                     "2 steps, none beyond 4"};
// Point-sampled checker / stripes: a discontinuous function of the coordinate. A shading point
// within the coordinate's rounding (~1e-5 cells) of a cell edge may land on either side, so such
// pixels take the other colour (the whole contrast); near the horizon, where a pixel spans many
// cells, that is a measurable share (measured: 4 and 6 of 19200 px, 0.03 %). 0.2 % of the
// pixels may differ by anything.
constexpr ParityGate kPointGate{2 * kStep, 0.2, 1.0,
                                "point-sampled discontinuity: pixels at a cell edge may take "
                                "either colour, up to 0.2 %"};
// Point-sampled noise: continuous, but at the horizon a pixel steps over many cells of the finest
// octaves, so the coordinate's rounding there (~1e-4 of the 60-unit coordinate) times the sum of
// the octaves' slopes moves the value by a few steps (measured: 0.25 % of the pixels beyond 2
// steps, all in the rows at the horizon, at most 5.6 steps): 0.5 % beyond 2 steps, none beyond 8.
constexpr ParityGate kPointNoiseGate{2 * kStep, 0.5, 8 * kStep,
                                     "point-sampled noise under-resolved at the horizon: 0.5 % "
                                     "beyond 2 steps, none beyond 8"};
// MSAA 4x: the floor's far edge (the horizon row, a grazing edge 200 units away) gets a different
// sample coverage where the GPU's and the reference's edge functions round differently (spec:
// edge pixels are free in the CTS; docs/CONVENTIONS.md gate "MSAA 4x": one sample's worth of
// contrast + 1 step). Measured: one row, 160 px = 0.83 %, 11.9 steps against the sky (a quarter
// of the floor-sky contrast is ~45 steps). 1 % beyond 2 steps, none beyond a quarter of 0.8.
constexpr ParityGate kMsaaEdgeGate{2 * kStep, 1.0, 0.2,
                                   "MSAA 4x: the horizon row's coverage, 1 sample's worth of "
                                   "contrast, 1 % of the pixels"};

struct Case {
  ProceduralPattern pattern;
  ProceduralFilter filter;
};
class ProceduralParity : public ::testing::TestWithParam<Case> {};

TEST_P(ProceduralParity, GrazingFloor) {
  const Case c = GetParam();
  const bool noise = c.pattern == ProceduralPattern::Noise;
  const bool point = c.filter == ProceduralFilter::None;
  const ParityResult r =
      expectParity(floorScene(pattern(c.pattern, c.filter)), floorSettings(),
                   point ? (noise ? kPointNoiseGate : kPointGate) : kContinuousGate);
  // The pattern is there: the floor's near quarter spans much of the two colours' difference
  // (0.85 in red; the noise's sum of octaves stays nearer its mean).
  float lo = 1.0f, hi = 0.0f;
  for (int y = r.cpu.height * 3 / 4; y < r.cpu.height; ++y)
    for (int x = 0; x < r.cpu.width; ++x) {
      lo = std::min(lo, r.gpu.at(x, y).r);
      hi = std::max(hi, r.gpu.at(x, y).r);
    }
  EXPECT_GT(hi - lo, noise ? 0.15f : 0.5f) << "no pattern on the GPU floor";
}

INSTANTIATE_TEST_SUITE_P(
    Patterns, ProceduralParity,
    ::testing::Values(Case{ProceduralPattern::Checker, ProceduralFilter::None},
                      Case{ProceduralPattern::Checker, ProceduralFilter::Analytic},
                      Case{ProceduralPattern::Stripes, ProceduralFilter::None},
                      Case{ProceduralPattern::Stripes, ProceduralFilter::Analytic},
                      Case{ProceduralPattern::Noise, ProceduralFilter::None},
                      Case{ProceduralPattern::Noise, ProceduralFilter::Analytic}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return std::string(toString(i.param.pattern)) +
             (i.param.filter == ProceduralFilter::Analytic ? "Analytic" : "Point");
    });

// Object space (the position, not the texture coordinate) and a noise footprint from the
// position's derivatives; MSAA 4x with sample-rate shading evaluates at each sample with that
// sample's derivatives in the quad. Sample shading is tested in object space only: on this floor
// the GPU's per-sample texture coordinate (interpolateAtSample(vUv)) is not perspective-correct,
// for plain textures too (docs/techniques/procedural-textures.md, "Found on the way"), a bug
// outside the procedural code that a uv-space case here would only repeat.
TEST(ProceduralParity, ObjectSpaceAndSampleShading) {
  ProceduralTexture c = pattern(ProceduralPattern::Checker, ProceduralFilter::Analytic);
  c.space = ProceduralSpace::Object;
  c.scale = 0.15f;
  c.offset = glm::vec3(0.5f);  // the floor is y = 0: keep it off a cell boundary in y
  expectParity(floorScene(c), floorSettings(), kContinuousGate);
  ProceduralTexture n = pattern(ProceduralPattern::Noise, ProceduralFilter::Analytic);
  n.space = ProceduralSpace::Object;
  RenderSettings s = floorSettings();
  s.aa.samples = 4;
  s.aa.sampleShading = true;
  expectParity(floorScene(n), s, kMsaaEdgeGate);
}

// The point of the filter, measured on the reference: far away the point-sampled checker is
// noise (neighbouring pixels jump between the colours), the filtered one converges to the mean.
TEST(ProceduralParity, AnalyticFilterRemovesFarAliasing) {
  const RenderSettings settings = floorSettings();
  const auto roughness = [&](const ImageF& im) {
    double sum = 0.0;
    int y0 = 0;  // the first floor row (the horizon), then the 10 rows below it
    while (y0 < im.height && im.at(0, y0) == settings.background) ++y0;
    const int y1 = std::min(im.height, y0 + 10);
    EXPECT_GT(y1 - y0, 5) << "no floor rows";
    for (int y = y0; y < y1; ++y)
      for (int x = 1; x < im.width; ++x) sum += std::abs(im.at(x, y).r - im.at(x - 1, y).r);
    return sum / std::max(1, (y1 - y0) * (im.width - 1));
  };
  const double point = roughness(cpuRenderer().render(
      floorScene(pattern(ProceduralPattern::Checker, ProceduralFilter::None)), floorSettings()));
  const double box = roughness(cpuRenderer().render(
      floorScene(pattern(ProceduralPattern::Checker, ProceduralFilter::Analytic)),
      floorSettings()));
  EXPECT_GT(point, 4.0 * box) << "point " << point << " analytic " << box;
}

}  // namespace
}  // namespace moire::test
