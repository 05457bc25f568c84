// render.texture from the command line: ground truth on the CPU backend, refused on the GPU with
// the field named and nothing written, and `moire texture-quality --json` end to end.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

using Result = moire::test::MoireRun;

Result run(const fs::path& dir, const std::string& args) {
  return moire::test::runMoire(dir, args);
}

}  // namespace

TEST(TextureCli, GroundTruthOnCpuOnly) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/checker_floor.json";
  fs::remove(dir / "gt.png");
  fs::remove(dir / "gpu.png");
  const Result cpu = run(dir, "render '" + scene +
                                  "' -o gt.png --backend cpu --size 64x36 "
                                  "--set render.texture.filter=ground_truth");
  EXPECT_EQ(cpu.code, 0) << cpu.err;
  // The estimate's error is reported (docs/techniques/ground-truth.md), nothing else.
  EXPECT_EQ(cpu.err.rfind("moire: ground truth: standard error worst ", 0), 0u) << cpu.err;
  EXPECT_EQ(std::count(cpu.err.begin(), cpu.err.end(), '\n'), 1) << cpu.err;
  EXPECT_TRUE(fs::exists(dir / "gt.png"));
  const Result gpu =
      run(dir, "render '" + scene +
                   "' -o gpu.png --size 64x36 --set render.texture.filter=ground_truth");
  EXPECT_EQ(gpu.code, 2);
  EXPECT_NE(gpu.err.find("render.texture.filter: ground_truth"), std::string::npos) << gpu.err;
  EXPECT_FALSE(fs::exists(dir / "gpu.png"));
}

// render --truth-error: the per-pixel standard error as an EXR, -1 where the sky is; refused,
// with nothing written, when the render has no ground-truth pixels.
TEST(TextureCli, TruthErrorImage) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/checker_floor.json";
  for (const char* f : {"gt.exr", "se.exr", "tri.png", "se2.exr"}) fs::remove(dir / f);
  const Result r = run(dir, "render '" + scene +
                                "' -o gt.exr --backend cpu --size 64x36 --truth-error se.exr "
                                "--set render.texture.filter=ground_truth");
  ASSERT_EQ(r.code, 0) << r.err;
  const moire::ImageF se = moire::readImageLinear((dir / "se.exr").string());
  ASSERT_EQ(se.width, 64);
  ASSERT_EQ(se.height, 36);
  EXPECT_EQ(se.at(32, 0).r, -1.0f);  // sky: no ground-truth fragment
  float worst = -1.0f;               // over the floor's rows (the bottom half of the image)
  for (int y = 18; y < 36; ++y)
    for (int x = 0; x < 64; ++x) {
      EXPECT_GE(se.at(x, y).r, 0.0f) << x << "," << y;
      worst = std::max(worst, se.at(x, y).r);
    }
  EXPECT_GT(worst, 0.0f);  // pixels a check edge crosses are not constant
  EXPECT_LT(worst, 1e-3f);
  const Result bad = run(
      dir, "render '" + scene + "' -o tri.png --backend cpu --size 64x36 --truth-error se2.exr");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--truth-error"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "tri.png"));
  EXPECT_FALSE(fs::exists(dir / "se2.exr"));
}

TEST(TextureCli, TextureQualityJson) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/checker_floor.json";
  fs::remove(dir / "mips.png");
  const Result r =
      run(dir, "texture-quality '" + scene + "' --json --size 96x54 --mip-picture mips.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["filters"].size(), 13u);
  EXPECT_GT(j["ground_truth_std_error_worst"].get<double>(), 0.0);
  EXPECT_LT(j["ground_truth_std_error_worst"].get<double>(), 2e-3);
  EXPECT_GE(j["ground_truth_lookups_per_pixel"].get<double>(), 256.0);
  double point = 0, trilinear = 0, aniso = 0;
  double flipPoint = 0, flipTrilinear = 0, flipAniso = 0;
  double hwAnisoGpu = 0, lodAnisoGpu = -1;
  for (const auto& f : j["filters"]) {
    EXPECT_GT(f["time_gpu_s"].get<double>(), 0.0);
    // NVIDIA FLIP (tools/dev installs it): a number for every filter on both paths.
    ASSERT_TRUE(f["flip_mean_gpu"].is_number()) << r.err;
    ASSERT_TRUE(f["flip_mean_cpu"].is_number());
    if (f["filter"] == "point") {
      point = f["psnr_cpu"].get<double>();
      flipPoint = f["flip_mean_cpu"].get<double>();
    }
    if (f["filter"] == "trilinear") {
      trilinear = f["psnr_cpu"].get<double>();
      flipTrilinear = f["flip_mean_cpu"].get<double>();
    }
    if (f["filter"] == "shader-aniso16") {
      aniso = f["psnr_cpu"].get<double>();
      flipAniso = f["flip_mean_cpu"].get<double>();
    }
    if (f["filter"] == "aniso16") hwAnisoGpu = f["psnr_gpu"].get<double>();
    if (f["filter"] == "shader-aniso16-lod") lodAnisoGpu = f["psnr_gpu"].get<double>();
  }
  // The N-probe filter through the sampler (filter = anisotropic_lod) at least as close to the
  // ground truth as the hardware's anisotropic filter on the same device
  // (docs/techniques/anisotropic-filtering.md).
  EXPECT_GE(lodAnisoGpu, hwAnisoGpu);
  // The course's ordering on the grazing floor: point < trilinear < anisotropic, in PSNR and
  // (lower is better) in FLIP.
  EXPECT_LT(point, trilinear);
  EXPECT_LT(trilinear, aniso);
  EXPECT_GT(flipPoint, flipTrilinear);
  EXPECT_GT(flipTrilinear, flipAniso);
  // The mip picture: 4 levels of the 128x128 checker at level 1's size (64) with 4 px gaps, 3
  // rows.
  const moire::ImageF mips = moire::readImageLinear((dir / "mips.png").string());
  EXPECT_EQ(mips.width, 4 * 64 + 3 * 4);
  EXPECT_EQ(mips.height, 3 * 64 + 2 * 4);
  const Result bad = run(dir, "texture-quality nothere.json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("nothere.json"), std::string::npos) << bad.err;
}
