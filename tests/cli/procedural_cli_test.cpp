// Procedural textures through the CLI (docs/techniques/procedural-textures.md): the shipped
// scenes render on the GPU path, a scene file's materials.<name>.procedural replaces the glTF's
// block with errors naming the field, and `moire procedural-quality` reproduces the study's
// ordering at a small size.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

TEST(ProceduralCli, ShippedSceneRendersAndBadBlockNamesTheField) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/procedural_noise.json";
  fs::remove(dir / "ok.png");
  const moire::test::MoireRun ok =
      moire::test::runMoire(dir, "render '" + scene + "' -o ok.png --backend gpu --size 96x54");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.err, "");
  EXPECT_TRUE(fs::exists(dir / "ok.png"));
  fs::remove(dir / "bad.png");
  const moire::test::MoireRun bad = moire::test::runMoire(
      dir, "render '" + scene +
               "' -o bad.png --backend cpu --size 32x16 --set materials.floor.procedural.duty=0.4");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("procedural_noise.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("materials.floor.procedural.duty: is not used by pattern noise"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

// The study at 96 x 54 with a 4 x 4 truth: the analytic prefilter beats no AA in the far interior
// (where the point-sampled checker aliases) and MSAA 4x does not (one shading per pixel), while
// MSAA 4x beats no AA on the geometric edges.
TEST(ProceduralCli, QualityStudyOrdering) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const moire::test::MoireRun r = moire::test::runMoire(
      dir, "procedural-quality '" + moire::test::sourceDir() +
               "/scenes/procedural_checker.json' --size 96x54 --truth-samples 4 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json js = nlohmann::json::parse(r.out);
  const nlohmann::json& rows = js["scenes"][0]["methods"];
  auto row = [&](const std::string& name) {
    for (const auto& m : rows)
      if (m["method"] == name) return m;
    ADD_FAILURE() << "no row " << name;
    return nlohmann::json();
  };
  const nlohmann::json none = row("none"), msaa = row("msaa 4x"), box = row("analytic prefilter");
  EXPECT_LT(box["far_interior_steps"].get<double>(),
            0.5 * none["far_interior_steps"].get<double>());
  EXPECT_GT(msaa["far_interior_steps"].get<double>(),
            0.8 * none["far_interior_steps"].get<double>());
  EXPECT_LT(msaa["edge_steps"].get<double>(), none["edge_steps"].get<double>());
}
