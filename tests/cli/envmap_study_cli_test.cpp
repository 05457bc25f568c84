// `moire envmap error-study` end to end (docs/techniques/reflection-probes.md): the JSON table, and
// bad input (a scene without the node, the GPU asked for the ray-traced reflection) gets one clear
// message and exit code 2.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

TEST(EnvmapStudyCli, PrintsTheTableAndRefusesBadInput) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  // Built by append: GCC 12's -Wrestrict misfires on "'" + std::string (a known false positive).
  std::string scene = "'";
  scene += moire::test::sourceDir();
  scene += "/scenes/env_room.json'";
  const moire::test::MoireRun r = moire::test::runMoire(
      dir, "envmap error-study " + scene +
               " --sizes 0.25,1.0 --size 48x36 --probe-size 16 --fsaa 1 --json --images .");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 2u);
  for (const auto& row : j["rows"]) {
    EXPECT_GT(row["pixels"].get<int>(), 0);
    EXPECT_GT(row["rmse"].get<double>(), 0.0);
    EXPECT_TRUE(row.contains("psnr_db"));
  }
  EXPECT_TRUE(fs::exists(dir / "probe-1.00.png"));
  EXPECT_TRUE(fs::exists(dir / "raytraced-0.25.png"));

  const auto noNode =
      moire::test::runMoire(dir, "envmap error-study " + scene + " --node nothere --size 8x8");
  EXPECT_EQ(noNode.code, 2);
  EXPECT_NE(noNode.err.find("nothere"), std::string::npos) << noNode.err;

  // The ray-traced reflection is the CPU reference's: the GPU path names the field and writes
  // nothing.
  const auto gpu = moire::test::runMoire(
      dir, "render " + scene +
               " --backend gpu --set render.environment.reflection=raytrace --set image.width=8 "
               "--set image.height=8 -o gpu.png");
  EXPECT_EQ(gpu.code, 2);
  EXPECT_NE(gpu.err.find("render.environment.reflection"), std::string::npos) << gpu.err;
  EXPECT_FALSE(fs::exists(dir / "gpu.png"));
}
