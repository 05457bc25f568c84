// The shipped special-texture-map scenes (docs/techniques/special-maps.md) render through `moire
// render` on both backends, and a scene file's materials.<name>.special replaces the glTF's block,
// with errors naming the scene file's field and nothing written.
#include <filesystem>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

// Each scene once (a process start with the validation layer costs about 1.4 s): the two GPU
// renders are checked by validation, the parity tests cover the CPU's pixels.
TEST(SpecialCli, ShippedScenesRender) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::pair<const char*, const char*> runs[] = {
      {"special_1d", "gpu"}, {"special_wood", "gpu"}, {"special_classification", "cpu"}};
  for (const auto& [scene, backend] : runs) {
    const std::string out = std::string(scene) + "-" + backend + ".png";
    fs::remove(dir / out);
    const moire::test::MoireRun r = moire::test::runMoire(
        dir, "render '" + moire::test::sourceDir() + "/scenes/" + scene + ".json' -o " + out +
                 " --backend " + backend + " --size 96x48");
    EXPECT_EQ(r.code, 0) << scene << " " << backend << ": " << r.err;
    EXPECT_EQ(r.err, "") << scene;
    EXPECT_TRUE(fs::exists(dir / out)) << out;
  }
}

TEST(SpecialCli, SceneFileBlockErrorsNameTheField) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/special_1d.json";
  fs::remove(dir / "bad.png");
  // A field toon does not read, set through the scene file's materials block.
  const moire::test::MoireRun bad =
      moire::test::runMoire(dir, "render '" + scene +
                                     "' -o bad.png --backend cpu --size 32x16 "
                                     "--set materials.toon.special.mode=toon "
                                     "--set materials.toon.special.spacing=2");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("moire: error: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("materials.toon.special.spacing: is not used by mode toon"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  // A valid replacement renders.
  const moire::test::MoireRun ok = moire::test::runMoire(
      dir, "render '" + scene +
               "' -o ok.png --backend cpu --size 32x16 --set materials.toon.special.mode=wood");
  EXPECT_EQ(ok.code, 0) << ok.err;
}
