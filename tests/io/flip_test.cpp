// io/flip: NVIDIA FLIP through the `flip` command (tools/dev installs it into .venv/). Missing,
// it fails: the texture-quality table and the anisotropy gate depend on it.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/flip.hpp"

namespace moire {
namespace {

ImageF checker(int w, int h, int cell, float lo, float hi) {
  ImageF img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = ((x / cell + y / cell) % 2) ? hi : lo;
      img.set(x, y, glm::vec4(v, v, v, 1.0f));
    }
  return img;
}

TEST(Flip, IsInstalled) {
  ASSERT_TRUE(findFlip().has_value()) << "run tools/dev setup, or set MOIRE_FLIP";
}

TEST(Flip, IdenticalImagesScoreZeroAndDifferentOnesDoNot) {
  if (!findFlip()) GTEST_FAIL() << "flip missing (see Flip.IsInstalled)";
  const ImageF a = checker(64, 48, 8, 0.05f, 0.8f);
  const FlipStats same = flipCompare(a, a);
  EXPECT_EQ(same.mean, 0.0);
  EXPECT_EQ(same.max, 0.0);
  EXPECT_EQ(same.p95, 0.0);
  // Grey instead of the checker: a large error everywhere (the checker's edges most).
  const ImageF grey = checker(64, 48, 8, 0.4f, 0.4f);
  const FlipStats far = flipCompare(a, grey);
  EXPECT_GT(far.mean, 0.2);
  EXPECT_GE(far.max, far.p95);
  EXPECT_GE(far.p95, far.mean * 0.5);
  // One changed pixel: the mean barely moves, the max does (why gates look at p95 / max too).
  ImageF one = a;
  one.set(10, 10, glm::vec4(1, 0, 0, 1));
  const FlipStats dot = flipCompare(a, one);
  EXPECT_LT(dot.mean, 0.01);
  EXPECT_GT(dot.max, 0.3);
}

TEST(Flip, SizesMustMatch) {
  EXPECT_THROW(flipCompare(ImageF(4, 4), ImageF(4, 5)), InputError);
}

}  // namespace
}  // namespace moire
