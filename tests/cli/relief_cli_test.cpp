// Relief mapping through the CLI (docs/techniques/relief-mapping.md): the shipped scene renders
// on the GPU path, and a scene file's materials.<name>.relief with a bad value is one message
// naming the scene file and the field, exit 2, no image written.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

TEST(ReliefCli, ShippedSceneRendersAndBadBlockNamesTheField) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/relief.json";
  fs::remove(dir / "ok.png");
  const moire::test::MoireRun ok =
      moire::test::runMoire(dir, "render '" + scene + "' -o ok.png --backend gpu --size 96x54");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err, "");
  EXPECT_TRUE(fs::exists(dir / "ok.png"));
  const struct {
    const char* set;
    const char* message;
  } bad[] = {
      {"materials.floor.relief.scale=0", "materials.floor.relief.scale: "},
      {"materials.floor.relief.method=steep", "materials.floor.relief.method: "},
      {"materials.floor.relief.height_texture=9",
       "materials.floor.relief.height_texture: texture 9 does not exist"},
  };
  for (const auto& b : bad) {
    fs::remove(dir / "bad.png");
    const moire::test::MoireRun r = moire::test::runMoire(
        dir, "render '" + scene + "' -o bad.png --backend cpu --size 32x16 --set " + b.set);
    EXPECT_EQ(r.code, 2) << b.set << ": " << r.err;
    EXPECT_NE(r.err.find("relief.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "bad.png"));
  }
}
