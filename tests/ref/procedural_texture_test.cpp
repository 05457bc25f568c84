// Procedural textures (docs/techniques/procedural-textures.md), the CPU reference's closed forms
// against brute-force numerical integration of the point-sampled pattern (the definition of the
// box filter), not against themselves.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/vec2.hpp>

#include "ref/procedural_texture.hpp"

namespace moire {
namespace {

// The pulse train (period 1, 1 on [0, duty)) averaged over [x - w/2, x + w/2] by the midpoint
// rule with n points: the definition, in double.
double numericPulseAverage(double x, double w, double duty, int n = 200000) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = x - 0.5 * w + (i + 0.5) * w / n;
    sum += (t - std::floor(t)) < duty ? 1.0 : 0.0;
  }
  return sum / n;
}

TEST(ProceduralTexture, PulseTrainAverageIsTheBoxFilter) {
  // Widths below and above the shortest run (the two branches), edges inside and outside,
  // coordinates far from the origin (the shift to [0, 1) keeps the precision).
  const float xs[] = {0.0f, 0.13f, 0.3f, 0.49f, 0.77f, 0.999f, -3.4f, 117.25f, 1023.6f};
  const float ws[] = {0.0f, 1e-4f, 0.05f, 0.2f, 0.6f, 1.0f, 2.7f, 11.3f};
  for (float duty : {0.5f, 0.2f, 0.85f})
    for (float x : xs)
      for (float w : ws) {
        const double want =
            w == 0.0f ? ((x - std::floor(x)) < duty ? 1.0 : 0.0) : numericPulseAverage(x, w, duty);
        // 1e-4: the midpoint rule's error (<= 1/n per edge crossed) and float rounding of x.
        EXPECT_NEAR(ref::pulseTrainAverage(x, w, duty), want, 1e-4)
            << "x " << x << " w " << w << " duty " << duty;
      }
}

ProceduralTexture pattern(ProceduralPattern p, ProceduralFilter f) {
  ProceduralTexture t;
  t.pattern = p;
  t.filter = f;
  t.scale = 1.0f;
  t.colorA = glm::vec3(1.0f);
  t.colorB = glm::vec3(0.0f);
  return t;
}

TEST(ProceduralTexture, FilteredCheckerIsTheAverageOverTheFootprintBox) {
  const ProceduralTexture point = pattern(ProceduralPattern::Checker, ProceduralFilter::None);
  const ProceduralTexture box = pattern(ProceduralPattern::Checker, ProceduralFilter::Analytic);
  // Point samples: colour A on even cells (floor(x) + floor(y) even), B on odd.
  EXPECT_EQ(ref::proceduralColor(point, {0.5f, 0.5f, 0.0f}, {}, {}).x, 1.0f);
  EXPECT_EQ(ref::proceduralColor(point, {1.5f, 0.5f, 0.0f}, {}, {}).x, 0.0f);
  EXPECT_EQ(ref::proceduralColor(point, {-0.5f, -0.5f, 0.0f}, {}, {}).x, 1.0f);
  // A footprint with ddx = (a, b), ddy = (c, d): the box filter over its bounding box
  // (|a| + |c|) x (|b| + |d|), integrated numerically on a 400 x 400 midpoint grid.
  struct Case {
    glm::vec2 centre, ddx, ddy;
  };
  const Case cases[] = {{{0.3f, 0.7f}, {0.8f, 0.1f}, {-0.2f, 0.5f}},
                        {{2.05f, -1.9f}, {0.1f, 0.0f}, {0.0f, 3.2f}},
                        {{10.5f, 4.25f}, {1.7f, 0.3f}, {0.4f, -1.1f}}};
  for (const Case& c : cases) {
    const glm::vec2 w(std::abs(c.ddx.x) + std::abs(c.ddy.x), std::abs(c.ddx.y) + std::abs(c.ddy.y));
    const int n = 400;
    double sum = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = c.centre.x - 0.5 * w.x + (i + 0.5) * w.x / n;
        const double y = c.centre.y - 0.5 * w.y + (j + 0.5) * w.y / n;
        sum += (static_cast<long>(std::floor(x)) + static_cast<long>(std::floor(y))) % 2 == 0;
      }
    const double want = sum / (double(n) * n);
    const glm::vec3 got = ref::proceduralColor(box, glm::vec3(c.centre, 0.0f),
                                               glm::vec3(c.ddx, 0.0f), glm::vec3(c.ddy, 0.0f));
    // 2 / n: the midpoint grid's error along the cell edges the box crosses.
    EXPECT_NEAR(got.x, want, 2.0 / n) << c.centre.x << ", " << c.centre.y;
  }
}

TEST(ProceduralTexture, StripesDutyAndNoiseFrequencyClamping) {
  ProceduralTexture s = pattern(ProceduralPattern::Stripes, ProceduralFilter::Analytic);
  s.duty = 0.25f;
  // A footprint of many periods averages to the duty (colour A's share).
  EXPECT_NEAR(ref::proceduralColor(s, {0.4f, 0.0f, 0.0f}, {40.0f, 0, 0}, {}).x, 0.25f, 1e-3f);
  // Noise: unfiltered and filtered agree where the footprint is far below one cell of the
  // finest octave; a footprint wider than 1 / 0.6 cells of the coarsest octave fades every
  // octave to the mean, colour (A + B) / 2.
  ProceduralTexture n = pattern(ProceduralPattern::Noise, ProceduralFilter::None);
  ProceduralTexture nf = pattern(ProceduralPattern::Noise, ProceduralFilter::Analytic);
  const glm::vec3 p(3.3f, 1.7f, 0.0f), tiny(1e-5f, 0, 0);
  EXPECT_EQ(ref::proceduralColor(n, p, tiny, tiny), ref::proceduralColor(nf, p, tiny, tiny));
  EXPECT_NEAR(ref::proceduralColor(nf, p, {2.0f, 0, 0}, {}).x, 0.5f, 1e-6f);
  // In between, the fade removes detail: the filtered values vary less than the point ones.
  double varPoint = 0.0, varFilt = 0.0;
  for (int i = 0; i < 200; ++i) {
    const glm::vec3 q(0.37f * static_cast<float>(i), 0.11f * static_cast<float>(i), 0.0f);
    const float a = ref::proceduralColor(n, q, {0.1f, 0, 0}, {}).x - 0.5f;
    const float b = ref::proceduralColor(nf, q, {0.1f, 0, 0}, {}).x - 0.5f;
    varPoint += a * a;
    varFilt += b * b;
  }
  EXPECT_LT(varFilt, varPoint);
}

}  // namespace
}  // namespace moire
