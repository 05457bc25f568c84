// render.aa.pattern: the positions both paths rasterize at (core/sample_patterns).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include <glm/common.hpp>

#include "core/sample_patterns.hpp"

namespace moire {
namespace {

std::vector<glm::vec2> pat(SamplePattern p, int n, uint32_t seed = 1) {
  return samplePattern(p, n, seed, {});
}

void expectInPixelAndSnapped(const std::vector<glm::vec2>& pos) {
  for (const glm::vec2& q : pos) {
    EXPECT_GE(q.x, 0.0f);
    EXPECT_LT(q.x, 1.0f);
    EXPECT_GE(q.y, 0.0f);
    EXPECT_LT(q.y, 1.0f);
    EXPECT_EQ(q.x * 256.0f, std::floor(q.x * 256.0f));
    EXPECT_EQ(q.y * 256.0f, std::floor(q.y * 256.0f));
  }
}

TEST(CoreSamplePatterns, StandardIsTheSpecTable) {
  // Vulkan 1.3 "Standard sample locations", 4 samples, typed in from the spec.
  const std::vector<glm::vec2> four = pat(SamplePattern::Standard, 4);
  ASSERT_EQ(four.size(), 4u);
  EXPECT_EQ(four[0], glm::vec2(0.375f, 0.125f));
  EXPECT_EQ(four[1], glm::vec2(0.875f, 0.375f));
  EXPECT_EQ(four[2], glm::vec2(0.125f, 0.625f));
  EXPECT_EQ(four[3], glm::vec2(0.625f, 0.875f));
  EXPECT_THROW(pat(SamplePattern::Standard, 3), std::invalid_argument);
}

TEST(CoreSamplePatterns, OrderedGridHasNRowsRgssHasNSquared) {
  const auto og = pat(SamplePattern::OrderedGrid, 4);
  EXPECT_EQ(distinctRows(og), 2);
  EXPECT_EQ(og[0], glm::vec2(0.25f, 0.25f));
  EXPECT_EQ(og[3], glm::vec2(0.75f, 0.75f));
  const auto rg = pat(SamplePattern::Rgss, 4);
  EXPECT_EQ(distinctRows(rg), 4);
  std::set<float> xs;
  for (auto q : rg) xs.insert(q.x);
  EXPECT_EQ(xs.size(), 4u);
  EXPECT_EQ(distinctRows(pat(SamplePattern::Rgss, 16)), 16);
  EXPECT_THROW(pat(SamplePattern::OrderedGrid, 8), std::invalid_argument);
}

TEST(CoreSamplePatterns, RooksAndQueensShareNoRowOrColumn) {
  for (SamplePattern p : {SamplePattern::NRooks, SamplePattern::Queens8}) {
    const auto q = pat(p, 8);
    std::set<int> rows, cols, d1, d2;
    for (auto s : q) {
      rows.insert(static_cast<int>(s.y * 8));
      cols.insert(static_cast<int>(s.x * 8));
      d1.insert(static_cast<int>(s.x * 8) - static_cast<int>(s.y * 8));
      d2.insert(static_cast<int>(s.x * 8) + static_cast<int>(s.y * 8));
    }
    EXPECT_EQ(rows.size(), 8u);
    EXPECT_EQ(cols.size(), 8u);
    if (p == SamplePattern::Queens8) {
      EXPECT_EQ(d1.size(), 8u);  // no two on a diagonal
      EXPECT_EQ(d2.size(), 8u);
    }
  }
  EXPECT_THROW(pat(SamplePattern::Queens8, 4), std::invalid_argument);
}

TEST(CoreSamplePatterns, RandomPatternsAreSeededAndStratified) {
  for (SamplePattern p : {SamplePattern::NRooks, SamplePattern::Jittered, SamplePattern::Poisson}) {
    const auto a = pat(p, 16, 7), b = pat(p, 16, 7), c = pat(p, 16, 8);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    expectInPixelAndSnapped(a);
  }
  // Jittered 16: one sample in each cell of the 4 x 4 grid.
  std::set<int> cells;
  for (auto q : pat(SamplePattern::Jittered, 16, 3))
    cells.insert(static_cast<int>(q.x * 4) + 4 * static_cast<int>(q.y * 4));
  EXPECT_EQ(cells.size(), 16u);
  // Poisson: no two samples closer than half the spacing of a 4 x 4 grid (0.125), which uniform
  // random 16 samples violate almost surely.
  const auto pd = pat(SamplePattern::Poisson, 16, 3);
  for (size_t i = 0; i < pd.size(); ++i)
    for (size_t j = i + 1; j < pd.size(); ++j) {
      glm::vec2 d = glm::abs(pd[i] - pd[j]);
      d = glm::min(d, glm::vec2(1.0f) - d);
      EXPECT_GT(std::sqrt(d.x * d.x + d.y * d.y), 0.125f) << i << " " << j;
    }
}

TEST(CoreSamplePatterns, CustomIsCheckedAndSnapped) {
  const auto c = samplePattern(SamplePattern::Custom, 2, 1, {{0.1f, 0.2f}, {0.999f, 0.5f}});
  EXPECT_EQ(c[0], glm::vec2(26.0f / 256.0f, 51.0f / 256.0f));
  EXPECT_EQ(c[1], glm::vec2(255.0f / 256.0f, 0.5f));  // rounds to 1.0, kept in the pixel
  EXPECT_THROW(samplePattern(SamplePattern::Custom, 3, 1, {{0.1f, 0.2f}}), std::invalid_argument);
  EXPECT_THROW(samplePattern(SamplePattern::Custom, 1, 1, {{1.0f, 0.2f}}), std::invalid_argument);
}

}  // namespace
}  // namespace moire
