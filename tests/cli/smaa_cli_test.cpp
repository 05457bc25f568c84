// SMAA from the command line (docs/techniques/smaa.md): render.post.method = smaa through --set on
// a shipped scene (also with depth edges), `moire post` on both backends with colour and depth
// edges, and bad input.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

moire::test::MoireRun run(const fs::path& dir, const std::string& args) {
  return moire::test::runMoire(dir, args);
}

}  // namespace

TEST(SmaaCli, RenderAndPostOnBothBackends) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/aa_foliage.json";
  const auto r = run(dir, "render '" + scene +
                              "' -o smaa.png --set render.post.method=smaa "
                              "--set render.post.smaa.preset=ultra --set render.post.overlay=true");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "smaa.png"));
  ASSERT_EQ(run(dir, "render '" + scene + "' -o plain.exr --backend cpu").code, 0);
  for (const char* backend : {"gpu", "cpu"}) {
    const std::string out = std::string("post-") + backend + ".png";
    const auto p = run(dir, "post plain.exr -o " + out + " --backend " + backend +
                                " --set render.post.method=smaa"
                                " --set render.post.smaa.edge_detection=color"
                                " --set render.post.smaa.threshold=0.08"
                                " --set render.post.smaa.max_search_steps=12");
    EXPECT_EQ(p.code, 0) << p.err;
    EXPECT_TRUE(fs::exists(dir / out));
    // Depth edges from an image's red channel (here the render itself stands in for a depth).
    const auto d = run(dir, "post plain.exr -o depth-" + out + " --backend " + backend +
                                " --depth plain.exr --set render.post.method=smaa"
                                " --set render.post.smaa.edge_detection=depth");
    EXPECT_EQ(d.code, 0) << d.err;
    // Depth edges in a scene render: the renderer hands its depth buffer to the post pass.
    const std::string rd = std::string("render-depth-") + backend + ".png";
    const auto z = run(dir, "render '" + scene + "' -o " + rd + " --backend " + backend +
                                " --set render.post.method=smaa"
                                " --set render.post.smaa.edge_detection=depth");
    EXPECT_EQ(z.code, 0) << z.err;
    EXPECT_TRUE(fs::exists(dir / rd));
  }
}

TEST(SmaaCli, BadInputIsOneClearError) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/aa_foliage.json";
  auto r = run(dir, "render '" + scene + "' -o x.png --set render.post.smaa.preset=extreme");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("render.post.smaa.preset"), std::string::npos) << r.err;
  r = run(dir, "render '" + scene + "' -o x.png --set render.post.smaa.max_search_steps=33");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("render.post.smaa.max_search_steps"), std::string::npos) << r.err;
  // `moire post` with depth edges and no --depth.
  ASSERT_EQ(run(dir, "render '" + scene + "' -o plain.exr --backend cpu").code, 0);
  r = run(dir,
          "post plain.exr -o y.png --set render.post.method=smaa "
          "--set render.post.smaa.edge_detection=depth");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--depth"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "y.png"));
}
