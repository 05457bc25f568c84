// The shipped projection-mapping and heat-map scenes through the CLI
// (docs/techniques/projection-mappings.md): they render on the CPU reference at a small size, and a
// bad mapping block or render.debug value is one "moire: error:" line naming the scene file and the
// field, exit 2, nothing written.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

std::string scene(const std::string& name) {
  std::string quoted(1, '\'');  // piecewise: GCC 12 -Wrestrict (bug 105329)
  quoted += moire::test::sourceDir();
  quoted += "/scenes/";
  quoted += name;
  quoted += ".json'";
  return quoted;
}

}  // namespace

TEST(MappingCli, ShippedScenesRender) {
  const fs::path dir = moire::test::testOutputDir("MappingCli.ShippedScenesRender");
  for (const char* s : {"mapping_projective", "distortion_sphere_angle"}) {
    const moire::test::MoireRun r = moire::test::runMoire(
        dir, "render " + scene(s) + " --backend cpu --size 48x40 -o " + s + ".png");
    EXPECT_EQ(r.code, 0) << s << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir / (std::string(s) + ".png"))) << s;
  }
}

TEST(MappingCli, BadValuesNameTheField) {
  const fs::path dir = moire::test::testOutputDir("MappingCli.BadValuesNameTheField");
  const moire::test::MoireRun a =
      moire::test::runMoire(dir, "render " + scene("mapping_sphere") +
                                     " --backend cpu --set materials.sphere.mapping.repeat=[0,1]"
                                     " -o a.png");
  EXPECT_EQ(a.code, 2);
  EXPECT_NE(a.err.find("mapping_sphere.json: materials.sphere.mapping.repeat: "), std::string::npos)
      << a.err;
  EXPECT_FALSE(fs::exists(dir / "a.png"));
  const moire::test::MoireRun b =
      moire::test::runMoire(dir, "render " + scene("mapping_sphere") +
                                     " --backend cpu --set render.debug=stretch -o b.png");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("render.debug: value \"stretch\" is not allowed"), std::string::npos)
      << b.err;
  EXPECT_FALSE(fs::exists(dir / "b.png"));
}
