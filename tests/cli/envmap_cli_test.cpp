// `moire envmap convert` end to end: a map converted and read back, and bad input gets one clear
// message and exit code 2 with nothing written.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

using Result = moire::test::MoireRun;

Result run(const fs::path& dir, const std::string& args) {
  return moire::test::runMoire(dir, args);
}

}  // namespace

TEST(EnvmapCli, ConvertsAndRefusesBadInput) {
  MOIRE_REQUIRE_ASSET(src, "env/openexr-images/OrientationLatLong.exr");
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  for (const std::string to : {"cube", "sphere", "paraboloid", "latlong"}) {
    const Result r =
        run(dir, "envmap convert '" + src + "' --to " + to + " --size 16 -o " + to + ".exr");
    EXPECT_EQ(r.code, 0) << to << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir / (to + ".exr"))) << to;
  }
  const Result faces = run(dir, "envmap convert cube.exr --to cube -o 'f_{face}.png'");
  EXPECT_EQ(faces.code, 0) << faces.err;
  EXPECT_TRUE(fs::exists(dir / "f_nz.png"));

  const Result missing = run(dir, "envmap convert nothere.exr --to cube -o out.exr");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nothere.exr"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "out.exr"));
  const Result badType = run(dir, "envmap convert cube.exr --to donut -o out.exr");
  EXPECT_EQ(badType.code, 2);
  EXPECT_NE(badType.err.find("--to"), std::string::npos) << badType.err;
  const Result badExt = run(dir, "envmap convert cube.exr --to latlong -o out.tiff");
  EXPECT_EQ(badExt.code, 2);
  EXPECT_NE(badExt.err.find("out.tiff"), std::string::npos) << badExt.err;
  EXPECT_FALSE(fs::exists(dir / "out.tiff"));
}

// --backend gpu: shaders/envmap_convert.comp runs (tests run with MOIRE_VALIDATION=1, so a
// validation message would reach stderr) and the result reads back as the requested map type.
TEST(EnvmapCli, ConvertsOnTheGpuWithCleanStderr) {
  MOIRE_REQUIRE_ASSET(src, "env/openexr-images/OrientationLatLong.exr");
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  for (const std::string to : {"cube", "sphere", "paraboloid", "latlong"}) {
    const Result r = run(dir, "envmap convert '" + src + "' --to " + to +
                                  " --size 16 --backend gpu -o " + to + ".exr");
    EXPECT_EQ(r.code, 0) << to << ": " << r.err;
    EXPECT_EQ(r.err, "") << to;
    EXPECT_TRUE(fs::exists(dir / (to + ".exr"))) << to;
  }
  // A cube source goes through the native cube view.
  const Result back = run(dir, "envmap convert cube.exr --to latlong --backend gpu -o back.exr");
  EXPECT_EQ(back.code, 0) << back.err;
  EXPECT_EQ(back.err, "");
  EXPECT_TRUE(fs::exists(dir / "back.exr"));
}

// `moire render` of a shipped environment-mapping scene on both backends (validation on: a
// message would reach stderr), and a scene file whose map is missing: one `moire: error:` line
// naming the scene file and render.environment.map, exit 2, nothing written.
TEST(EnvmapCli, RendersReflectiveScenesAndNamesABadMap) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  const std::string scene = moire::test::sourceDir() + "/scenes/envmap_cube.json";
  for (const std::string backend : {"gpu", "cpu"}) {
    const Result r = run(dir, "render '" + scene + "' --backend " + backend + " -o " + backend +
                                  ".png --set image.width=48 --set image.height=32");
    EXPECT_EQ(r.code, 0) << backend << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_TRUE(fs::exists(dir / (backend + ".png")));
  }
  std::ofstream(dir / "bad.json") << R"({"gltf": ")" << moire::test::sourceDir()
                                  << R"(/scenes/envmap/sphere.gltf",
    "render": {"environment": {"map": "missing.hdr", "background": true}}})";
  const Result bad = run(dir, "render bad.json -o bad.png");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("moire: error:"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("render.environment.map"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("missing.hdr"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}
