// The viewer's pure parts: orbit camera math, the file watcher, the schema the panel is built from.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "io/scene_file.hpp"
#include "support/test_env.hpp"
#include "viewer/orbit_camera.hpp"
#include "viewer/shader_watch.hpp"

namespace fs = std::filesystem;
using moire::viewer::OrbitCamera;

namespace {

void expectNear(glm::vec3 a, glm::vec3 b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(OrbitCamera, LookingAtReproducesTheEye) {
  // 1e-5: a few float ulps of the asin/atan2/sin/cos round trip at distances near 5.
  const glm::vec3 eye(3.0f, 2.0f, -1.5f), target(0.5f, -0.25f, 1.0f);
  const OrbitCamera c = OrbitCamera::lookingAt(eye, target);
  expectNear(c.eye(), eye, 1e-5f);
  EXPECT_NEAR(c.distance, glm::length(eye - target), 1e-5f);
}

TEST(OrbitCamera, OrbitKeepsDistanceZoomDividesIt) {
  OrbitCamera c = OrbitCamera::lookingAt({0, 0, 4}, {0, 0, 0});
  c.orbit(100.0f, -40.0f);
  EXPECT_NEAR(glm::length(c.eye() - c.target), 4.0f, 1e-5f);
  EXPECT_NEAR(c.yaw, -1.0f, 1e-6f);  // 100 px at 0.01 rad/px, dragging right turns left
  c.zoom(2.0f);
  EXPECT_NEAR(c.distance, 4.0f / 1.21f, 1e-5f);
  // Pitch stays inside (-pi/2, pi/2) however far one drags, so the view never flips.
  c.orbit(0.0f, 1e6f);
  EXPECT_LT(c.pitch, 1.5708f);
  EXPECT_GT(glm::length(c.eye() - c.target), 0.0f);
}

TEST(OrbitCamera, PanMovesThePointUnderTheCursorWithIt) {
  // Looking down -z from distance 2 with a 90 degree fov over 200 px: the view is 2*2*tan(45) = 4
  // units tall, 0.02 units a pixel. Dragging 50 px right moves the target 1 unit left (-x).
  OrbitCamera c = OrbitCamera::lookingAt({0, 0, 2}, {0, 0, 0});
  c.pan(50.0f, 0.0f, 200.0f, 90.0f);
  expectNear(c.target, {-1.0f, 0.0f, 0.0f}, 1e-5f);
  c.pan(0.0f, 25.0f, 200.0f, 90.0f);  // dragging down (+y on screen) moves it up
  expectNear(c.target, {-1.0f, 0.5f, 0.0f}, 1e-5f);
}

TEST(FileWatch, SeesEditsAppendsAndNewFiles) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  fs::remove_all(dir);
  fs::create_directories(dir / "include");
  std::ofstream(dir / "a.frag") << "one";
  moire::viewer::FileWatch w;
  w.setPaths({dir});
  EXPECT_FALSE(w.changed()) << "the first call records the state";
  EXPECT_FALSE(w.changed());
  std::ofstream(dir / "a.frag", std::ios::app) << " two";  // size changes
  EXPECT_TRUE(w.changed());
  EXPECT_FALSE(w.changed());
  std::ofstream(dir / "include" / "b.glsl") << "x";  // a new file in a sub-folder
  EXPECT_TRUE(w.changed());
  fs::remove(dir / "include" / "b.glsl");
  EXPECT_TRUE(w.changed());
}

TEST(ShaderCheck, ReportsFileAndLineOfTheFirstError) {
  const fs::path dir = moire::test::testOutputDir(moire::test::currentTestName());
  fs::remove_all(dir);
  fs::create_directories(dir / "include");
  std::ofstream(dir / "good.frag") << "#version 450\nlayout(location=0) out vec4 c;\n"
                                      "void main() { c = vec4(1.0); }\n";
  EXPECT_EQ(moire::viewer::compileAllShaders(dir.string(), ""), "");
  std::ofstream(dir / "bad.frag") << "#version 450\nlayout(location=0) out vec4 c;\n"
                                     "void main() {\n  c = vec4(1.0) +;\n}\n";
  const std::string err = moire::viewer::compileAllShaders(dir.string(), "");
  EXPECT_NE(err.find("bad.frag:4:"), std::string::npos) << err;
}

TEST(SchemaForPanel, ListsEveryFieldWithItsChoices) {
  const auto schema = moire::sceneFieldSchema();
  const auto paths = moire::sceneFieldPaths();
  ASSERT_EQ(schema.size(), paths.size());
  for (size_t i = 0; i < schema.size(); ++i) EXPECT_EQ(schema[i].path, paths[i]);
  bool sawMethod = false, sawSamples = false;
  for (const auto& f : schema) {
    if (f.path == "render.aa.method") {
      sawMethod = true;
      EXPECT_EQ(f.names, (std::vector<std::string>{"none", "msaa", "fsaa", "csaa"}));
      EXPECT_EQ(f.defaultJson, "\"msaa\"");
    }
    if (f.path == "render.aa.samples") {
      sawSamples = true;
      EXPECT_EQ(f.oneOf, (std::vector<int>{1, 2, 4, 8, 16, 32, 64}));
    }
  }
  EXPECT_TRUE(sawMethod);
  EXPECT_TRUE(sawSamples);
  // Environment mapping: its fields reach the panel with their choices.
  bool sawEnvMap = false, sawCubeLookup = false;
  for (const auto& f : schema) {
    sawEnvMap |= f.path == "render.environment.map";
    if (f.path == "render.environment.cube_lookup") {
      sawCubeLookup = true;
      EXPECT_EQ(f.names, (std::vector<std::string>{"native", "faces"}));
    }
  }
  EXPECT_TRUE(sawEnvMap);
  EXPECT_TRUE(sawCubeLookup);
}
