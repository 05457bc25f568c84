// `moire bake lightmap` and light-mapped renders end to end (docs/techniques/light-maps.md), on the
// shipped scene (scenes/lightmap*.json, tools/make_scenes.py) and copies of it with broken blocks.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

std::string src(const std::string& rel) {
  std::string q(1, '\'');
  q += moire::test::sourceDir();
  q += "/";
  q += rel;
  q += "'";
  return q;
}

// One "moire: error:" line naming `what`, exit 2.
void expectError(const moire::test::MoireRun& r, const std::string& what) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("moire: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace

TEST(LightmapCli, BakesAndRendersOnBothPaths) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const auto bake = moire::test::runMoire(
      dir, "bake lightmap " + src("scenes/lightmap.json") +
               " --material boxes --size 32 --samples 4 --threads 2 -o boxes.exr");
  ASSERT_EQ(bake.code, 0) << bake.err;
  EXPECT_NE(bake.out.find("material \"boxes\", TEXCOORD_1, ao"), std::string::npos) << bake.out;
  const moire::ImageF lm = moire::readImageLinear((dir / "boxes.exr").string());
  EXPECT_EQ(lm.width, 32);
  EXPECT_EQ(lm.height, 32);
  // Every texel the boxes' 15 faces cover or the dilation reaches is written (alpha 1), the
  // rest of the atlas is empty, and AO lies in [0, 1].
  int written = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const glm::vec4 v = lm.at(x, y);
      written += v.a == 1.0f;
      EXPECT_TRUE(v.r >= 0.0f && v.r <= 1.0f) << x << "," << y;
    }
  EXPECT_GT(written, 200);
  EXPECT_LT(written, 32 * 32);

  // The shipped scene with its committed light maps, on both paths: they agree (the parity
  // suite's light-map gate, one 8-bit step).
  for (const char* b : {"gpu", "cpu"}) {
    const auto r =
        moire::test::runMoire(dir, "render " + src("scenes/lightmap.json") +
                                       " --size 80x60 --backend " + b + " -o " + b + ".exr");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(moire::test::runMoire(dir, "compare gpu.exr cpu.exr --max-abs 0.0039").code, 0);
}

TEST(LightmapCli, BadInputIsOneClearError) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = src("scenes/lightmap.json");
  expectError(moire::test::runMoire(dir, "bake lightmap " + scene + " --material nope -o a.exr"),
              "no material named \"nope\"");
  // Both materials have a lightmap block: which one is asked.
  expectError(moire::test::runMoire(dir, "bake lightmap " + scene + " -o a.exr"), "--material");
  expectError(
      moire::test::runMoire(dir, "bake lightmap " + scene + " --material floor -o missing/a.exr"),
      "does not exist");
  EXPECT_FALSE(fs::exists(dir / "a.exr"));
  // Block fields are checked where they are written (here: --set, i.e. the scene file; the
  // other fields in tests/io/lightmap_block_test.cpp).
  expectError(moire::test::runMoire(
                  dir, "render " + scene + " --set materials.floor.lightmap.mode=bogus -o x.png"),
              "materials.floor.lightmap.mode");
  // A light map that does not exist: the render says which field and file.
  expectError(
      moire::test::runMoire(
          dir, "render " + scene + " --set materials.floor.lightmap.image=nothere.exr -o x.png"),
      "materials.floor.lightmap.image: file not found");
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}
