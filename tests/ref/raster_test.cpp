// Rasterization rules of the CPU reference: the top-left fill rule (watertight fans and meshes,
// every sample covered exactly once), the standard sample locations, MSAA half-plane coverage,
// clipping. Expected values are derived by hand in the comments or from the spec's tables.
#include <bit>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ref/raster.hpp"

namespace moire::ref {
namespace {

constexpr int kW = 32, kH = 32;

// Adds one per covered pixel (single sample at the pixel centre).
struct CountBuffer {
  std::vector<int> n = std::vector<int>(kW * kH, 0);
  void add(glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    rasterizeCoverage(a, b, c, kW, kH, 1, [&](int x, int y, uint32_t m) {
      ASSERT_EQ(m, 1u);
      ++n[static_cast<size_t>(y * kW + x)];
    });
  }
  int at(int x, int y) const { return n[static_cast<size_t>(y * kW + x)]; }
};

// The Vulkan 1.3 spec's table "Standard sample locations", typed in again from the spec.
const std::vector<std::vector<glm::vec2>> kSpecLocations = {
    {{0.5f, 0.5f}},
    {{0.75f, 0.75f}, {0.25f, 0.25f}},
    {{0.375f, 0.125f}, {0.875f, 0.375f}, {0.125f, 0.625f}, {0.625f, 0.875f}},
    {{0.5625f, 0.3125f},
     {0.4375f, 0.6875f},
     {0.8125f, 0.5625f},
     {0.3125f, 0.1875f},
     {0.1875f, 0.8125f},
     {0.0625f, 0.4375f},
     {0.6875f, 0.9375f},
     {0.9375f, 0.0625f}},
    {{0.5625f, 0.5625f},
     {0.4375f, 0.3125f},
     {0.3125f, 0.625f},
     {0.75f, 0.4375f},
     {0.1875f, 0.375f},
     {0.625f, 0.8125f},
     {0.8125f, 0.6875f},
     {0.6875f, 0.1875f},
     {0.375f, 0.875f},
     {0.5f, 0.0625f},
     {0.25f, 0.125f},
     {0.125f, 0.75f},
     {0.0f, 0.5f},
     {0.9375f, 0.25f},
     {0.875f, 0.9375f},
     {0.0625f, 0.0f}}};

TEST(RefRasterSamples, StandardLocationsMatchTheSpecTable) {
  const int counts[] = {1, 2, 4, 8, 16};
  for (size_t i = 0; i < 5; ++i) {
    const auto& got = standardSampleLocations(counts[i]);
    ASSERT_EQ(got.size(), kSpecLocations[i].size());
    for (size_t s = 0; s < got.size(); ++s) {
      EXPECT_EQ(got[s], kSpecLocations[i][s]) << counts[i] << " samples, sample " << s;
      EXPECT_EQ(standardSampleLocationsFixed(counts[i])[s],
                glm::ivec2(kSpecLocations[i][s] * 256.0f));
    }
  }
  EXPECT_THROW(standardSampleLocations(3), std::invalid_argument);
}

// Eight triangles around the pixel centre (16.5, 16.5), outer vertices on the square
// [10.5, 22.5]^2 (corners and edge midpoints). Every edge passes through pixel centres. By the
// top-left rule the square's left and top sides are in, right and bottom out, so exactly the
// pixels with centres in [10.5, 22.5)^2, i.e. x, y in 10..21, are covered, each exactly once.
void checkSquareFan(bool reverseWinding) {
  const glm::vec2 c(16.5f, 16.5f);
  const glm::vec2 ring[8] = {{22.5f, 16.5f}, {22.5f, 22.5f}, {16.5f, 22.5f}, {10.5f, 22.5f},
                             {10.5f, 16.5f}, {10.5f, 10.5f}, {16.5f, 10.5f}, {22.5f, 10.5f}};
  CountBuffer buf;
  for (int i = 0; i < 8; ++i) {
    if (reverseWinding)
      buf.add(c, ring[(i + 1) % 8], ring[i]);
    else
      buf.add(c, ring[i], ring[(i + 1) % 8]);
  }
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int expected = (x >= 10 && x <= 21 && y >= 10 && y <= 21) ? 1 : 0;
      EXPECT_EQ(buf.at(x, y), expected) << "pixel " << x << "," << y;
    }
}

TEST(RefRasterFillRule, EightTriangleFanAtPixelCentreCoversEachPixelOnce) {
  checkSquareFan(false);
}
TEST(RefRasterFillRule, FanWithOppositeWindingCoversTheSame) {
  checkSquareFan(true);
}

// Twelve triangles with irregular angles around a pixel centre: no pixel is covered twice, and
// every pixel whose centre lies well inside the fan's polygon (distance < 7 px from the centre;
// the polygon's inradius is >= 9 cos(21 deg) = 8.4 px) is covered exactly once.
TEST(RefRasterFillRule, IrregularFanIsWatertight) {
  const glm::vec2 c(15.5f, 16.5f);
  const float deg[12] = {0, 27, 61, 90, 118, 150, 180, 203, 241, 270, 305, 333};
  std::vector<glm::vec2> ring;
  for (float d : deg) {
    const float a = d * 3.14159265f / 180.0f;
    ring.emplace_back(c.x + 9.0f * std::cos(a), c.y + 9.0f * std::sin(a));
  }
  CountBuffer buf;
  for (size_t i = 0; i < ring.size(); ++i) buf.add(c, ring[i], ring[(i + 1) % ring.size()]);
  EXPECT_EQ(buf.at(15, 16), 1) << "the pixel whose centre is the shared vertex";
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      EXPECT_LE(buf.at(x, y), 1) << "pixel " << x << "," << y;
      const float dx = static_cast<float>(x) + 0.5f - c.x, dy = static_cast<float>(y) + 0.5f - c.y;
      if (dx * dx + dy * dy < 49.0f) {
        EXPECT_EQ(buf.at(x, y), 1) << "pixel " << x << "," << y;
      }
    }
}

// A 8x8 grid of 2x2-pixel squares with vertices on pixel centres, (2.5 + 2i, 2.5 + 2j), each
// split along alternating diagonals. Horizontal, vertical and diagonal edges all pass through
// pixel centres. The union is [2.5, 18.5)^2 under the top-left rule: pixels 2..17, once each.
TEST(RefRasterFillRule, GridOfTrianglesSharingEdgesCoversEachPixelOnce) {
  CountBuffer buf;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const glm::vec2 p00(2.5f + 2.0f * static_cast<float>(i), 2.5f + 2.0f * static_cast<float>(j));
      const glm::vec2 p10 = p00 + glm::vec2(2, 0), p01 = p00 + glm::vec2(0, 2),
                      p11 = p00 + glm::vec2(2, 2);
      if ((i + j) % 2) {
        buf.add(p00, p10, p11);
        buf.add(p00, p11, p01);
      } else {
        buf.add(p00, p10, p01);
        buf.add(p10, p11, p01);
      }
    }
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int expected = (x >= 2 && x <= 17 && y >= 2 && y <= 17) ? 1 : 0;
      EXPECT_EQ(buf.at(x, y), expected) << "pixel " << x << "," << y;
    }
}

// The same grid with the interior vertices moved by odd multiples of 1/256 px (so edges run at
// arbitrary slopes): the boundary is unchanged, so the covered set is the same, once each.
TEST(RefRasterFillRule, JitteredMeshCoversEachPixelOnce) {
  glm::vec2 v[9][9];
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) {
      v[j][i] = glm::vec2(2.5f + 2.0f * static_cast<float>(i), 2.5f + 2.0f * static_cast<float>(j));
      if (i > 0 && i < 8 && j > 0 && j < 8)
        v[j][i] += glm::vec2(static_cast<float>((i * 37 + j * 11) % 151 - 75),
                             static_cast<float>((i * 17 + j * 53) % 151 - 75)) /
                   256.0f;
    }
  CountBuffer buf;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      if ((i * 3 + j) % 2) {
        buf.add(v[j][i], v[j][i + 1], v[j + 1][i + 1]);
        buf.add(v[j][i], v[j + 1][i + 1], v[j + 1][i]);
      } else {
        buf.add(v[j][i], v[j][i + 1], v[j + 1][i]);
        buf.add(v[j][i + 1], v[j + 1][i + 1], v[j + 1][i]);
      }
    }
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int expected = (x >= 2 && x <= 17 && y >= 2 && y <= 17) ? 1 : 0;
      EXPECT_EQ(buf.at(x, y), expected) << "pixel " << x << "," << y;
    }
}

TEST(RefRasterFillRule, ZeroAreaTriangleProducesNothing) {
  int hits = 0;
  EXPECT_FALSE(rasterizeCoverage({1.5f, 1.5f}, {5.5f, 5.5f}, {9.5f, 9.5f}, kW, kH, 1,
                                 [&](int, int, uint32_t) { ++hits; }));
  // Distinct inputs that snap onto one line (all within 1/512 px of y = 3).
  EXPECT_FALSE(rasterizeCoverage({1.0f, 3.0f}, {9.0f, 3.001f}, {20.0f, 2.999f}, kW, kH, 1,
                                 [&](int, int, uint32_t) { ++hits; }));
  EXPECT_EQ(hits, 0);
}

TEST(RefRasterSnap, RoundsToNearestEvenIn256ths) {
  EXPECT_EQ(snapToSubPixel(1.0f), 256);
  EXPECT_EQ(snapToSubPixel(1.0f + 1.0f / 512.0f), 256);  // tie: to even
  EXPECT_EQ(snapToSubPixel(1.0f + 3.0f / 512.0f), 258);  // tie: to even
  EXPECT_EQ(snapToSubPixel(-0.75f), -192);
}

TEST(RefRasterFacing, SignedAreaIsPositiveCounterClockwise) {
  // Spec 28.7.1 with y down: (0,0) -> (0,1) -> (1,0) runs counter-clockwise on screen (down,
  // then up-right), a = -1/2 (0*1 - 0*0 + 0*0 - 1*1 + 1*0 - 0*0) = +1/2.
  const ScreenVertex a{0, 0}, b{0, 256}, c{256, 0};
  EXPECT_EQ(twiceSignedArea(a, b, c), 256 * 256);
  EXPECT_EQ(twiceSignedArea(a, c, b), -256 * 256);
}

// MSAA 4x: a half-plane edge through pixel (10, 10) covers exactly the standard sample positions
// on its side. Each case is a large triangle with one edge on the line and the opposite vertex
// far away, so only that edge crosses the pixel. Masks worked out by hand from the 4x table
// s0 (0.375, 0.125), s1 (0.875, 0.375), s2 (0.125, 0.625), s3 (0.625, 0.875).
uint32_t maskAt(glm::vec2 a, glm::vec2 b, glm::vec2 c, int samples, int px = 10, int py = 10) {
  uint32_t mask = 0;
  rasterizeCoverage(a, b, c, kW, kH, samples, [&](int x, int y, uint32_t m) {
    if (x == px && y == py) mask = m;
  });
  return mask;
}

TEST(RefRasterMsaa, FourSampleHalfPlanesCoverTheSamplesOnTheirSide) {
  // x < 10.5: samples with x offset < 0.5 are s0 (0.375) and s2 (0.125).
  EXPECT_EQ(maskAt({10.5f, -50.0f}, {10.5f, 60.0f}, {-60.0f, 5.0f}, 4), 0b0101u);
  // x > 10.5: s1, s3.
  EXPECT_EQ(maskAt({10.5f, -50.0f}, {10.5f, 60.0f}, {80.0f, 5.0f}, 4), 0b1010u);
  // y < 10.5: s0 (0.125), s1 (0.375).
  EXPECT_EQ(maskAt({-50.0f, 10.5f}, {60.0f, 10.5f}, {5.0f, -60.0f}, 4), 0b0011u);
  // x + y < 21 (local x + y < 1): sums 0.5, 1.25, 0.75, 1.5 -> s0, s2.
  EXPECT_EQ(maskAt({-40.0f, 61.0f}, {61.0f, -40.0f}, {-60.0f, -60.0f}, 4), 0b0101u);
  // Horizontal edge through s1 (y offset 0.375), triangle below: a top edge, s1 is in, with s2
  // and s3 below it.
  EXPECT_EQ(maskAt({-50.0f, 10.375f}, {60.0f, 10.375f}, {5.0f, 80.0f}, 4), 0b1110u);
  // The same edge with the triangle above: a bottom edge, s1 is out; only s0 is above.
  EXPECT_EQ(maskAt({-50.0f, 10.375f}, {60.0f, 10.375f}, {5.0f, -60.0f}, 4), 0b0001u);
  // Vertical edge through s2 (x offset 0.125), triangle to the right: a left edge, all four in.
  EXPECT_EQ(maskAt({10.125f, -50.0f}, {10.125f, 60.0f}, {80.0f, 5.0f}, 4), 0b1111u);
  // Triangle to the left of it: a right edge, none in.
  EXPECT_EQ(maskAt({10.125f, -50.0f}, {10.125f, 60.0f}, {-60.0f, 5.0f}, 4), 0u);
}

// A sloped line through pixel (10, 10) (endpoints exact in 1/256 px, so snapping does not move
// it), for every sample count: the covered count equals the number of the spec table's positions
// on the triangle's side; the line passes through none of them (checked), so the two sides add
// up to N.
TEST(RefRasterMsaa, SlopedHalfPlaneCountMatchesTheSpecTableForEveryCount) {
  const glm::dvec2 p(-20.0, 13.0), q(40.0, 7.53125);
  const int counts[] = {1, 2, 4, 8, 16};
  for (size_t i = 0; i < 5; ++i) {
    const int n = counts[i];
    int below = 0;
    for (const glm::vec2 s : kSpecLocations[i]) {
      const glm::dvec2 d = glm::dvec2(10.0 + s.x, 10.0 + s.y) - p;
      const double cross = (q.x - p.x) * d.y - (q.y - p.y) * d.x;
      ASSERT_NE(cross, 0.0) << "choose another line: it passes through a sample";
      if (cross > 0.0) ++below;  // y grows downwards: positive cross is below the line
    }
    const uint32_t mb = maskAt({-20.0f, 13.0f}, {40.0f, 7.53125f}, {10.0f, 100.0f}, n);
    const uint32_t ma = maskAt({-20.0f, 13.0f}, {40.0f, 7.53125f}, {10.0f, -80.0f}, n);
    EXPECT_EQ(std::popcount(mb), below) << n << " samples";
    EXPECT_EQ(std::popcount(ma), n - below) << n << " samples";
    EXPECT_EQ(mb & ma, 0u) << n << " samples";
  }
}

TEST(RefRasterMsaa, InteriorPixelHasEverySample) {
  for (int n : {1, 2, 4, 8, 16}) {
    const uint32_t full = (1u << n) - 1u;
    EXPECT_EQ(maskAt({0.0f, 0.0f}, {30.0f, 0.0f}, {0.0f, 30.0f}, n, 5, 5), full) << n;
  }
}

// ---------------------------------------------------------------------------------------------
// Clipping.

ClipVertex cv(float x, float y, float z, float w, float attr) {
  ClipVertex v;
  v.clip = {x, y, z, w};
  v.v.fill(attr);
  return v;
}

TEST(RefClip, InsideTriangleIsUnchanged) {
  const ClipPolygon p =
      clipTriangle(cv(0, 0, 0.5f, 1, 0), cv(1, 0, 0.5f, 1, 1), cv(0, 1, 0.5f, 1, 2));
  ASSERT_EQ(p.count, 3);
  EXPECT_EQ(p.verts[1].clip, glm::vec4(1, 0, 0.5f, 1));
}

TEST(RefClip, NearPlaneCutsAtZZero) {
  // One vertex behind the near plane (z = -1, w = 1); the edges to it are cut halfway in z
  // between z = 1 and z = -1, i.e. at t = 1/2, attribute 0.5 * (a + b).
  const ClipPolygon p = clipTriangle(cv(0, 0, 1, 2, 0), cv(1, 0, 1, 2, 2), cv(0, 1, -1, 1, 4));
  ASSERT_EQ(p.count, 4);
  for (int i = 0; i < p.count; ++i) {
    EXPECT_GE(p.verts[i].clip.z, 0.0f);
    EXPECT_LE(p.verts[i].clip.z, p.verts[i].clip.w);
  }
  // The new vertices: on edge (v1, v2) at t = 1/2: clip (0.5, 0.5, 0, 1.5), attribute 3; on edge
  // (v2, v0): (0, 0.5, 0, 1.5), attribute 2.
  EXPECT_EQ(p.verts[2].clip, glm::vec4(0.5f, 0.5f, 0.0f, 1.5f));
  EXPECT_FLOAT_EQ(p.verts[2].v[0], 3.0f);
  EXPECT_EQ(p.verts[3].clip, glm::vec4(0.0f, 0.5f, 0.0f, 1.5f));
  EXPECT_FLOAT_EQ(p.verts[3].v[0], 2.0f);
}

TEST(RefClip, SharedEdgeGetsTheSameNewVertexFromBothSides) {
  // Edge (a, b) crosses z = 0; the two triangles traverse it in opposite directions. Attributes:
  // a 1, b 5, the third vertices 100 and 200, so only the new vertex on (a, b) has one in (1, 5).
  const ClipVertex a = cv(0.3f, 0.1f, 0.7f, 1.3f, 1), b = cv(-0.2f, 0.4f, -0.9f, 0.7f, 5);
  const ClipVertex c1 = cv(0.9f, -0.5f, 0.5f, 1.1f, 100), c2 = cv(-0.8f, -0.6f, 0.6f, 1.0f, 200);
  const ClipPolygon p1 = clipTriangle(a, b, c1), p2 = clipTriangle(b, a, c2);
  auto find = [](const ClipPolygon& p, ClipVertex& out) {
    for (int i = 0; i < p.count; ++i)
      if (std::abs(p.verts[i].clip.z) < 1e-6f && p.verts[i].v[0] > 1.0f && p.verts[i].v[0] < 5.0f) {
        out = p.verts[i];
        return true;
      }
    return false;
  };
  ClipVertex x1, x2;
  ASSERT_TRUE(find(p1, x1));
  ASSERT_TRUE(find(p2, x2));
  EXPECT_EQ(x1.clip, x2.clip);  // bit-identical: no crack between the two after snapping
  EXPECT_EQ(x1.v, x2.v);
}

TEST(RefClip, EntirelyBehindOrBeyondIsEmpty) {
  EXPECT_EQ(clipTriangle(cv(0, 0, -1, 1, 0), cv(1, 0, -2, 1, 0), cv(0, 1, -0.1f, 1, 0)).count, 0);
  EXPECT_EQ(clipTriangle(cv(0, 0, 2, 1, 0), cv(1, 0, 3, 1, 0), cv(0, 1, 1.5f, 1, 0)).count, 0);
  const float nan = std::nanf("");
  EXPECT_EQ(clipTriangle(cv(nan, 0, 0.5f, 1, 0), cv(1, 0, 0.5f, 1, 0), cv(0, 1, 0.5f, 1, 0)).count,
            0);
}

TEST(RefClip, GuardBandKeepsHugeCoordinatesFinite) {
  const ClipPolygon p = clipTriangle(cv(-1e9f, -1e9f, 0.5f, 1, 0), cv(1e9f, -1e9f, 0.5f, 1, 0),
                                     cv(0, 1e9f, 0.5f, 1, 0));
  ASSERT_GE(p.count, 3);
  for (int i = 0; i < p.count; ++i) {
    const ScreenVertex s = toScreen(p.verts[i].clip, 16384, 16384);
    EXPECT_LT(std::abs(s.x), int64_t{1} << 28);
    EXPECT_LT(std::abs(s.y), int64_t{1} << 28);
  }
}

}  // namespace
}  // namespace moire::ref
