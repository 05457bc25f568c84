// Temporal AA from the command line (docs/techniques/taa.md): `moire render --frames N` with
// --all-frames on both backends, `moire taa-quality --json` on a tiny size, and bad input (one
// message naming the file or option and the field, exit 2, nothing written).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

moire::test::MoireRun run(const fs::path& dir, const std::string& args) {
  return moire::test::runMoire(dir, args);
}

}  // namespace

TEST(TaaCli, FramesAndAllFramesOnBothBackends) {
  const fs::path dir = moire::test::freshWorkDir();
  const std::string scene = moire::test::sourceDir() + "/scenes/taa_floor.json";
  for (const char* backend : {"gpu", "cpu"}) {
    const fs::path seq = dir / backend;
    fs::create_directories(seq);
    const auto r = run(dir, "render '" + scene + "' --size 40x24 --frames 3 --all-frames -o " +
                                backend + "/ --backend " + backend);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"frame_0000.png", "frame_0001.png", "frame_0002.png"})
      EXPECT_TRUE(fs::exists(seq / f)) << backend << " " << f;
    // The last frame alone, written to -o: the same image as the sequence's last.
    const std::string last = std::string("last-") + backend + ".png";
    ASSERT_EQ(run(dir, "render '" + scene + "' --size 40x24 --frames 3 -o " + last + " --backend " +
                           backend)
                  .code,
              0);
    EXPECT_EQ(moire::readImage8((dir / last).string()).data,
              moire::readImage8((seq / "frame_0002.png").string()).data);
  }
}

TEST(TaaCli, QualityJsonHasBothStudies) {
  const fs::path dir = moire::test::freshWorkDir();
  const std::string scene = moire::test::sourceDir() + "/scenes/taa_cube.json";
  const auto r =
      run(dir, "taa-quality '" + scene + "' --size 24x16 --frames 2 --truth-samples 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto js = nlohmann::json::parse(r.out);
  const auto& s = js["scenes"][0];
  // none, MSAA 4x, FSAA 2x, SMAA, TAA after 1 and 2 frames, TAA with the LOD bias.
  EXPECT_EQ(s["static"].size(), 7u);
  ASSERT_EQ(s["moving"].size(), 4u);  // none, MSAA 4x, TAA, TAA with the LOD bias
  EXPECT_EQ(s["moving"][2]["psnr_per_frame_db"].size(), 2u);
}

TEST(TaaCli, BadInputIsOneClearError) {
  const fs::path dir = moire::test::freshWorkDir();
  const std::string scene = moire::test::sourceDir() + "/scenes/taa_floor.json";
  auto r = run(dir, "render '" + scene + "' --frames 2 --all-frames -o x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("x.png: -o: with --all-frames, a folder"), std::string::npos) << r.err;
  r = run(dir, "render '" + scene + "' -o x.png --set render.post.taa.color_space=lab");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("taa_floor.json: render.post.taa.color_space"), std::string::npos) << r.err;
  r = run(dir, "render '" + scene + "' '" + scene + "' --frames 2 -o out/");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frames"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// `moire post` runs one image through the post pass: TAA has no sequence there, so it says so
// instead of returning the image unchanged.
TEST(TaaCli, PostRefusesTaa) {
  const fs::path dir = moire::test::freshWorkDir();
  const std::string scene = moire::test::sourceDir() + "/scenes/taa_floor.json";
  ASSERT_EQ(run(dir, "render '" + scene + "' --size 16x16 -o in.exr").code, 0);
  const auto r = run(dir, "post in.exr -o out.png --set render.post.method=taa");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("render.post.method: taa resolves a frame sequence"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}
