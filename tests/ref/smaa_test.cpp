// SMAA's tables (core/smaa.cpp) against values worked out by hand from their definitions, the CPU
// reference's passes (src/ref/smaa.cpp) against hand-built edge patterns, and the claim that SMAA
// lowers the error against a supersampled ground truth on geometric edges of a shipped scene.
// Expected values come from the geometry written in the comments, never from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "core/edge_mask.hpp"
#include "core/smaa.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "ref/cpu_renderer.hpp"
#include "ref/post.hpp"
#include "ref/post_test_images.hpp"
#include "ref/smaa.hpp"
#include "ref/supersample.hpp"

namespace moire {
namespace {

glm::vec2 area(int e1, int e2, int d1, int d2) {
  const SmaaTable& t = smaaAreaTable();
  const SmaaTexel p = smaaAreaTexel(e1, e2, d1, d2);
  return {t.at(p.x, p.y, 0), t.at(p.x, p.y, 1)};
}

TEST(SmaaTables, AreaOfHandWorkedShapes) {
  // No crossing at either end: a straight edge, nothing to blend (pattern 0).
  EXPECT_EQ(area(kCrossNone, kCrossNone, 3, 5), glm::vec2(0.0f));
  // L, near-side step at the start, line of 2 pixels: the silhouette runs from (0, -0.5) to
  // (1, 0); pixel 0 holds the triangle 1 x 0.5 / 2 = 0.25 on the near side; pixel 1 nothing.
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossNone, 0, 1).x, 0.25f);
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossNone, 0, 1).y, 0.0f);
  EXPECT_EQ(area(kCrossNear, kCrossNone, 1, 0), glm::vec2(0.0f));
  // L of 4 pixels, far side: (0, 0.5) to (2, 0): pixel 1 spans heights 0.25..0, area 0.125.
  EXPECT_FLOAT_EQ(area(kCrossFar, kCrossNone, 1, 2).y, 0.125f);
  // Z of one pixel: (0, -0.5) to (1, 0.5) crosses zero at 0.5: two triangles of 0.125.
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossFar, 0, 0).x, 0.125f);
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossFar, 0, 0).y, 0.125f);
  // U of one pixel, both steps near: two triangles 0.5 x 0.5 / 2 on the near side.
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossNear, 0, 0).x, 0.25f);
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossNear, 0, 0).y, 0.0f);
  // A crossing on both sides of an end gives it no direction: like no crossing.
  EXPECT_EQ(area(kCrossBoth, kCrossNone, 0, 4), glm::vec2(0.0f));
  EXPECT_EQ(area(kCrossBoth, kCrossNear, 2, 2), area(kCrossNone, kCrossNear, 2, 2));
}

TEST(SmaaTables, AreaSumsToTheTriangleAndMirrors) {
  for (int d = 1; d < kSmaaAreaSide; d += 7) {
    // The L triangle of a d-pixel line: legs d / 2 and 1 / 2, area d / 8, over its pixels.
    double sum = 0.0;
    for (int i = 0; i < d; ++i) sum += area(kCrossFar, kCrossNone, i, d - 1 - i).y;
    EXPECT_NEAR(sum, d / 8.0, 1e-5) << d;
    // Mirroring the line along itself swaps its ends and keeps the sides.
    for (int i = 0; i < d; ++i) {
      EXPECT_EQ(area(kCrossNear, kCrossFar, i, d - 1 - i),
                area(kCrossFar, kCrossNear, d - 1 - i, i))
          << d << " " << i;
      EXPECT_EQ(area(kCrossNear, kCrossNone, i, d - 1 - i),
                area(kCrossNone, kCrossNear, d - 1 - i, i))
          << d << " " << i;
    }
  }
}

glm::vec2 diagArea(int e1, int e2, int d1, int d2) {
  const SmaaTable& t = smaaAreaTable();
  const SmaaTexel p = smaaDiagAreaTexel(e1, e2, d1, d2);
  return {t.at(p.x, p.y, 0), t.at(p.x, p.y, 1)};
}

TEST(SmaaTables, DiagonalAreasOfHandWorkedLines) {
  // Open ends: the staircase's own 45-degree line v = u + 0.5 cuts a 0.5 x 0.5 corner (1/8) off
  // the pixel and off the one above it, wherever the pixel sits in the run.
  for (int d1 : {0, 3, 16})
    for (int d2 : {1, 5, 16}) {
      EXPECT_NEAR(diagArea(kDiagOpen, kDiagOpen, d1, d2).x, 0.125f, 1e-6) << d1 << " " << d2;
      EXPECT_NEAR(diagArea(kDiagOpen, kDiagOpen, d1, d2).y, 0.125f, 1e-6) << d1 << " " << d2;
    }
  // Flat at both ends, one cell before and two after (n = 4): through (-2, -1) and (3, 3),
  // v = 0.8 u + 0.6. Above it in [0,1]^2: the integral of 0.4 - 0.8 u over [0, 0.5] = 0.1; below
  // it in [0,1] x [1,2]: the integral of 0.8 u - 0.4 over [0.5, 1] = 0.1.
  EXPECT_NEAR(diagArea(kDiagFlat, kDiagFlat, 1, 2).x, 0.1f, 1e-6);
  EXPECT_NEAR(diagArea(kDiagFlat, kDiagFlat, 1, 2).y, 0.1f, 1e-6);
  // Steep at both ends: through (-1, -1) and (3, 4), v = 1.25 u + 0.25: above it in [0,1]^2,
  // the integral of 0.75 - 1.25 u over [0, 0.6] = 0.225; below it in [0,1] x [1,2], the
  // integral of 1.25 u - 0.75 over [0.6, 1] = 0.1.
  EXPECT_NEAR(diagArea(kDiagSteep, kDiagSteep, 1, 2).x, 0.225f, 1e-6);
  EXPECT_NEAR(diagArea(kDiagSteep, kDiagSteep, 1, 2).y, 0.1f, 1e-6);
  // The orthogonal half is untouched by the diagonal one beside it.
  EXPECT_EQ(smaaAreaTable().width, 4 * kSmaaAreaSide + 4 * kSmaaDiagSide);
  EXPECT_FLOAT_EQ(area(kCrossNear, kCrossNone, 0, 1).x, 0.25f);
}

TEST(SmaaTables, SearchDecodesTheBlock) {
  const SmaaTable& t = smaaSearchTable();
  const auto at = [&](int along, int cross) {
    return glm::vec4(t.at(along, cross, 0), t.at(along, cross, 1), t.at(along, cross, 2),
                     t.at(along, cross, 3));
  };
  const int both = smaaSearchCode(0, 0, 1, 1);  // a and b on the line (near row)
  // Clear block: both pixels continue the line either way, the search goes on.
  EXPECT_EQ(at(both, 0), glm::vec4(2, 2, 1, 1));
  // A crossing at the start of a (near side): going back the block is on the line but the
  // search stops past a; going forward a is cut off from its predecessor at once.
  EXPECT_EQ(at(both, smaaSearchCode(0, 0, 1, 0)), glm::vec4(2, 0, 0, 0));
  // A far-side crossing at the start of b cuts a from b: back, only b; forward, only a.
  EXPECT_EQ(at(both, smaaSearchCode(0, 1, 0, 0)), glm::vec4(1, 1, 0, 0));
  // Only a on the line: back, the line ended at b already (0); forward a then the end.
  EXPECT_EQ(at(smaaSearchCode(0, 0, 1, 0), 0), glm::vec4(0, 1, 0, 0));
  // The far row's own edges are not part of this line.
  EXPECT_EQ(at(smaaSearchCode(1, 1, 1, 1), 0), at(both, 0));
}

TEST(SmaaTables, ThresholdUnitsAreExact) {
  // 0.1 of full scale = 25.5 levels = 255000 units (one level of luma is 10000 units).
  EXPECT_EQ(smaaThresholdUnits(0.1f), 255000);
  EXPECT_EQ(smaaThresholdUnits(0.05f), 127500);
  EXPECT_EQ(smaaThresholdUnits(0.15f), 382500);
  EXPECT_EQ(smaaPresetValues(SmaaPreset::Ultra).searchSteps, 32);
  EXPECT_FLOAT_EQ(smaaPresetValues(SmaaPreset::Low).threshold, 0.15f);
}

PostSettings smaa(SmaaPreset p = SmaaPreset::High) {
  PostSettings s;
  s.method = PostMethod::Smaa;
  s.smaa.preset = p;
  return s;
}

TEST(RefSmaa, EdgesOfAStepAndLocalContrastAdaptation) {
  // Black | white at column 5: a left edge on column 5 only, no top edges.
  const ImageF in = test::verticalEdgeImage(10, 4, 5);
  const ImageF e = ref::smaaEdges(in, SmaaSettings{});
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 10; ++x) {
      EXPECT_EQ(e.at(x, y).r, x == 5 ? 1.0f : 0.0f) << x;
      EXPECT_EQ(e.at(x, y).g, 0.0f);
    }
  // A weak step (grey 0.3 -> 0.45 encoded, 0.15 >= 0.1) right next to a strong one (0.45 -> 1):
  // the strong one is more than twice the weak one, so the weak edge is dropped (SMAA 3.1).
  ImageF lca(8, 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 8; ++x) {
      const float enc = x < 3 ? 0.3f : (x == 3 ? 0.45f : 1.0f);
      lca.set(x, y, glm::vec4(glm::vec3(srgbToLinear(enc)), 1.0f));
    }
  const ImageF le = ref::smaaEdges(lca, SmaaSettings{});
  EXPECT_EQ(le.at(3, 0).r, 0.0f) << "weak edge next to a strong one";
  EXPECT_EQ(le.at(4, 0).r, 1.0f) << "the strong edge";
}

TEST(RefSmaa, StaircaseWeightsAreTheLShapeAreas) {
  // One step: rows 0..3 black; row 4 black for x < 6, white from x = 6; rows 5.. white. The top
  // edge of row 4 runs from x = 6 to the right border (no crossing there), with a near-side
  // crossing (the left edge of (6, 4)) at its start: an L towards the right.
  ImageF in(20, 8, glm::vec4(0, 0, 0, 1));
  for (int y = 4; y < 8; ++y)
    for (int x = (y == 4 ? 6 : 0); x < 20; ++x) in.set(x, y, glm::vec4(1.0f));
  const ImageF e = ref::smaaEdges(in, SmaaSettings{});
  const ImageF w = ref::smaaWeights(e, SmaaSettings{});
  // Line of top edges in row 4: x = 6 .. 19, 14 pixels, L from (0, -0.5) to (7, 0): pixel i
  // spans heights -0.5 (7 - i) / 7 .. -0.5 (6 - i) / 7, area (13 - 2 i) / 28 near side.
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(w.at(6 + i, 4).r, (13.0 - 2.0 * i) / 28.0, 1e-6) << i;
  for (int i = 7; i < 14; ++i) EXPECT_EQ(w.at(6 + i, 4).r, 0.0f) << i;
  // The blend: pixel (6, 4) takes 13/28 of the black pixel above it.
  const ImageF out = ref::smaaBlend(in, w);
  EXPECT_NEAR(out.at(6, 4).r, 1.0 - 13.0 / 28.0, 1e-6);
  EXPECT_EQ(out.at(15, 4), in.at(15, 4));
}

TEST(RefSmaa, DiagonalStaircaseGetsTheEighthCorners) {
  // A 45-degree staircase (white below y = x + 0.5 at pixel centres): every top edge is a line of
  // one pixel with a near-side crossing at its start and a far-side one at its end, a Z whose
  // pixel holds 1/8 on each side (two triangles 0.5 x 0.5 / 2) — the corner a 45-degree line
  // cuts off each staircase pixel. So the white pixel under the step takes 1/8 of the black one
  // above, and that one 1/8 of the white one. HIGH's diagonal patterns find the same line here
  // (a staircase run with open ends keeps 45 degrees), so the result is the same with them.
  ImageF in(24, 24, glm::vec4(0, 0, 0, 1));
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x)
      if (y > x) in.set(x, y, glm::vec4(1.0f));
  PostSettings ortho = smaa();
  ortho.smaa.diagSteps = 0;
  const ImageF out = ref::postProcess(in, smaa());
  const ImageF orthoOut = ref::postProcess(in, ortho);
  for (int x = 4; x < 18; ++x) {
    // Away from the ends (the image corners), where the two differ in how the line ends.
    EXPECT_EQ(orthoOut.at(x, x), out.at(x, x)) << x;
    EXPECT_EQ(orthoOut.at(x, x + 1), out.at(x, x + 1)) << x;
    EXPECT_NEAR(out.at(x, x + 1).r, 0.875f, 1e-6) << x;  // white, first below the step
    EXPECT_NEAR(out.at(x, x).r, 0.125f, 1e-6) << x;      // black, above it
    EXPECT_EQ(out.at(x, x + 3), in.at(x, x + 3));
    EXPECT_EQ(out.at(x + 3, x), in.at(x + 3, x));
  }
}

// White below the line y = y0 + slope * x, black above, with each pixel's exact coverage
// (64 x 64 samples) as the truth, and the aliased image (one sample at the centre).
struct HalfPlane {
  ImageF aliased, truth;
};
HalfPlane halfPlane(int w, int h, float y0, float slope) {
  HalfPlane r{ImageF(w, h), ImageF(w, h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i)
          in += (y + (j + 0.5f) / 64.0f > y0 + slope * (x + (i + 0.5f) / 64.0f)) ? 1 : 0;
      const float c = static_cast<float>(in) / 4096.0f;
      r.truth.set(x, y, glm::vec4(glm::vec3(c), 1.0f));
      const bool centre = y + 0.5f > y0 + slope * (x + 0.5f);
      r.aliased.set(x, y, glm::vec4(glm::vec3(centre ? 1.0f : 0.0f), 1.0f));
    }
  return r;
}
double meanAbs(const ImageF& a, const ImageF& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.pixels.size(); i += 4) s += std::abs(a.pixels[i] - b.pixels[i]);
  return s / static_cast<double>(a.pixels.size() / 4);
}

// Diagonal patterns (HIGH's 8 steps) against the orthogonal ones alone on near-45-degree edges,
// both ways round, against each pixel's exact coverage. Measured: the diagonal patterns cut the
// orthogonal error by 31 to 83 %; the gate asks for 20 % (why: a real gain, not noise — the
// same settings with diagonals off would fail it, being equal).
TEST(RefSmaa, DiagonalPatternsBeatOrthogonalNearDiagonals) {
  for (float slope : {0.8f, 0.9f, 0.95f, 1.05f, 1.1f, 1.25f, -0.9f, -1.1f}) {
    const HalfPlane hp = halfPlane(96, 96, slope > 0 ? 2.0f : 94.0f, slope);
    PostSettings on = smaa(SmaaPreset::High), off = on;
    off.smaa.diagSteps = 0;
    const double none = meanAbs(hp.aliased, hp.truth);
    const double eOn = meanAbs(ref::postProcess(hp.aliased, on), hp.truth);
    const double eOff = meanAbs(ref::postProcess(hp.aliased, off), hp.truth);
    std::cout << "[smaa diag] slope " << slope << ": mean error none " << none << ", orthogonal "
              << eOff << ", with diagonals " << eOn << "\n";
    EXPECT_LT(eOff, none) << slope;
    EXPECT_LT(eOn, 0.8 * eOff) << slope;
  }
}

TEST(RefSmaa, FlatAndBelowThresholdUnchanged) {
  const ImageF flat(17, 9, glm::vec4(0.3f, 0.2f, 0.7f, 1.0f));
  EXPECT_EQ(ref::postProcess(flat, smaa(SmaaPreset::Ultra)).pixels, flat.pixels);
  // A staircase of two greys given sRGB-encoded: 0.50 vs 0.54 are levels 128 and 138, a luma
  // difference of 10 levels < ULTRA's 0.05 (12.75 levels); 0.50 vs 0.60 (128, 153) is above.
  const auto stairs = [](float a, float b) {
    ImageF img = test::slopeImage(48, 16, 4.0f, 0.2f);
    for (size_t i = 0; i < img.pixels.size(); ++i)
      if (i % 4 != 3) img.pixels[i] = srgbToLinear(img.pixels[i] > 0.5f ? b : a);
    return img;
  };
  const ImageF low = stairs(0.50f, 0.54f);
  EXPECT_EQ(ref::postProcess(low, smaa(SmaaPreset::Ultra)).pixels, low.pixels);
  const ImageF high = stairs(0.50f, 0.60f);
  EXPECT_NE(ref::postProcess(high, smaa(SmaaPreset::Ultra)).pixels, high.pixels);
  // A checkerboard has crossings on both sides of every line end: no direction, no blend.
  const ImageF checker = test::checkerImage(16, 16, 0.2f, 0.9f);
  EXPECT_EQ(ref::postProcess(checker, smaa(SmaaPreset::Ultra)).pixels, checker.pixels);
}

TEST(RefSmaa, SearchStepsLimitTheLine) {
  // A near-horizontal staircase with 46-pixel runs: LOW (4 steps, at most 9 pixels each way)
  // cannot see both ends of a run, ULTRA (32 steps) can, so their weights differ.
  const ImageF in = test::slopeImage(200, 24, 6.0f, 1.0f / 46.0f);
  const ImageF e = ref::smaaEdges(in, SmaaSettings{});
  SmaaSettings low, ultra;
  low.preset = SmaaPreset::Low;
  ultra.preset = SmaaPreset::Ultra;
  EXPECT_NE(ref::smaaWeights(e, low).pixels, ref::smaaWeights(e, ultra).pixels);
}

// The quality claim on a shipped scene: SMAA lowers the mean error against the supersampled
// ground truth on geometric edges (ID-render mask, core/edge_mask.hpp) of scenes/aa_foliage
// (alpha-tested leaves). The check can fail: SMAA with a threshold no edge reaches changes
// nothing and must not pass it.
TEST(RefSmaa, ReducesEdgeErrorOnShippedFoliage) {
  const std::string path = std::string(MOIRE_SOURCE_DIR) + "/scenes/aa_foliage.json";
  const SceneFile sf = loadSceneOrGltf(path, {});
  const Scene scene = loadSceneGltf(sf);
  auto cpu = makeCpuRenderer();
  RenderSettings s = sf.settings;
  s.aa.method = AaMethod::None;
  s.post = PostSettings{};
  constexpr int k = 4;
  const ImageF truth = ref::renderSupersampled(*cpu, scene, s, k, 4);
  RenderSettings idSettings = s;
  idSettings.width *= k;
  idSettings.height *= k;
  idSettings.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  const std::vector<uint8_t> mask =
      geometricEdgeMask(cpu->render(idScene(scene), idSettings), k, 1);
  int edgePixels = 0;
  for (uint8_t m : mask) edgePixels += m;
  ASSERT_GT(edgePixels, 200) << "the leaves have edges";
  const ImageF plain = cpu->render(scene, s);
  const double none = maskedErrorSteps(plain, truth, mask);
  const auto errorWith = [&](PostSettings p) {
    return maskedErrorSteps(ref::postProcess(plain, p), truth, mask);
  };
  const double high = errorWith(smaa(SmaaPreset::High));
  PostSettings off = smaa();
  off.smaa.threshold = 1.0f;  // only a black-to-white step reaches it: none in this scene
  const double noop = errorWith(off);
  std::cout << "[smaa quality] aa_foliage edge pixels " << edgePixels << ": none " << none
            << ", smaa high " << high << ", smaa threshold 1 " << noop << " (8-bit steps)\n";
  // Why 0.85: SMAA blends a third to a half of an aliased step's contrast on the pixels next to
  // a step; on this scene that must show as at least 15 % less mean edge error.
  EXPECT_LT(high, 0.85 * none);
  EXPECT_FALSE(noop < 0.85 * none) << "the check must be able to fail";
}

}  // namespace
}  // namespace moire
