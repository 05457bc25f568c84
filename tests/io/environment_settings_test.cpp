// render.environment (docs/techniques/environment-maps.md): defaults, the map read relative to the
// scene file with the sphere frame applied, and bad input reported under the field that caused it.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/environment.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/envmap_io.hpp"
#include "io/gltf_loader.hpp"
#include "io/scene_file.hpp"
#include "io_test_util.hpp"
#include "support/test_env.hpp"

namespace moire {
namespace {

using test::TempDir;

TEST(IoEnvironment, DefaultsAreNoEnvironment) {
  const SceneFile f = parseSceneFile(R"({"gltf": "a.gltf"})", "s.json");
  const EnvironmentSettings d;
  EXPECT_FALSE(f.settings.environment.map);
  EXPECT_TRUE(f.settings.environment.file.empty());
  EXPECT_EQ(f.settings.environment.intensity, 1.0f);
  EXPECT_EQ(f.settings.environment.intensity, d.intensity);
  EXPECT_FALSE(f.settings.environment.background);
  EXPECT_EQ(f.settings.environment.cubeLookup, CubeLookup::Native);
  EXPECT_EQ(f.settings.environment.sphere.toViewer, glm::vec3(0, 0, 1));
}

TEST(IoEnvironment, MapIsReadRelativeToTheSceneFileWithItsFrame) {
  TempDir dir;
  EnvMap m;
  m.type = EnvMapType::Sphere;
  m.faces.emplace_back(8, 8, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  std::filesystem::create_directories(dir.path() / "maps");
  writeEnvMap(m, dir.file("maps/ball.exr"));
  test::writeText(dir.file("scene.json"), R"({"gltf": "a.gltf", "render": {"environment": {
      "map": "maps/ball.exr", "type": "sphere", "sphere_direction": [1, 0, 0],
      "intensity": 2, "background": true, "cube_lookup": "faces"}}})");
  const SceneFile f = loadSceneFile(dir.file("scene.json"));
  const EnvironmentSettings& e = f.settings.environment;
  ASSERT_TRUE(e.map);
  EXPECT_EQ(e.map->type, EnvMapType::Sphere);
  EXPECT_EQ(e.map->faces[0].width, 8);
  EXPECT_EQ(e.map->sphere.toViewer, glm::vec3(1, 0, 0));
  EXPECT_NEAR(e.map->faces[0].at(3, 3).g, 0.5f, 1e-3f);
  EXPECT_EQ(e.intensity, 2.0f);
  EXPECT_TRUE(e.background);
  EXPECT_EQ(e.cubeLookup, CubeLookup::Faces);
}

TEST(IoEnvironment, BadInputNamesTheField) {
  TempDir dir;
  test::writeText(dir.file("scene.json"),
                  R"({"gltf": "a.gltf", "render": {"environment": {"map": "nope.hdr"}}})");
  EXPECT_INPUT_ERROR(loadSceneFile(dir.file("scene.json")), "render.environment.map", "nope.hdr");
  test::writeText(dir.file("bad.png"), "not a png");
  test::writeText(dir.file("scene2.json"),
                  R"({"gltf": "a.gltf", "render": {"environment": {"map": "bad.png"}}})");
  EXPECT_INPUT_ERROR(loadSceneFile(dir.file("scene2.json")), "render.environment.map", "bad.png");
  EXPECT_INPUT_ERROR(
      parseSceneFile(R"({"gltf": "a", "render": {"environment": {"background": true}}})", "s.json"),
      "render.environment.background", "needs render.environment.map");
  EXPECT_INPUT_ERROR(
      parseSceneFile(R"({"gltf": "a", "render": {"environment": {"type": "cubic"}}})", "s.json"),
      "render.environment.type", "cubic");
  EXPECT_INPUT_ERROR(parseSceneFile(R"({"gltf": "a", "render": {"environment": {
      "sphere_direction": [0, 2, 0]}}})",
                                    "s.json"),
                     "render.environment.sphere_up", "parallel");
  EXPECT_INPUT_ERROR(
      parseSceneFile(R"({"gltf": "a", "render": {"environment": {"intensity": -1}}})", "s.json"),
      "render.environment.intensity", "out of range");
}

// The shipped scenes (tools/make_scenes.py envmap_scenes) name maps of the type they say.
TEST(IoEnvironment, ShippedScenesLoadTheirMaps) {
  for (const char* t : {"latlong", "sphere", "cube", "paraboloid"}) {
    SCOPED_TRACE(t);
    const SceneFile f = loadSceneFile(test::sourceDir() + "/scenes/envmap_" + t + ".json");
    ASSERT_TRUE(f.settings.environment.map);
    EXPECT_STREQ(toString(f.settings.environment.map->type), t);
    EXPECT_TRUE(f.settings.environment.background);
  }
}

// The reflection block: from the glTF's extras.moire, replaced by the scene file's materials
// block, through --set, and its errors naming where the block came from.
TEST(IoEnvironment, ReflectionBlockFromGltfSceneFileAndSet) {
  TempDir dir;
  test::json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {
      {{"name", "mirror"},
       {"extras", {{"moire", {{"reflection", {{"factor", 0.75}, {"roughness", 0.25}}}}}}}},
      {{"name", "plain"}}};
  const std::string gltf = dir.file("m.gltf");
  test::writeText(gltf, doc.dump());
  const std::string head = R"({"gltf": ")" + gltf + R"(")";
  const Scene a = loadSceneGltf(parseSceneFile(head + "}", "s.json"));
  EXPECT_EQ(a.materials[0].reflection.factor, 0.75f);
  EXPECT_EQ(a.materials[0].reflection.roughness, 0.25f);
  EXPECT_FALSE(a.materials[1].reflection.reflective());
  // A block given without factor is a mirror (factor 1).
  const Scene b = loadSceneGltf(parseSceneFile(
      head + R"(, "materials": {"plain": {"reflection": {"roughness": 0.5}}}})", "s.json"));
  EXPECT_EQ(b.materials[1].reflection.factor, 1.0f);
  EXPECT_EQ(b.materials[1].reflection.roughness, 0.5f);
  const Scene c =
      loadSceneGltf(parseSceneFile(head + "}", "s.json", {"materials.*.reflection.factor=0.5"}));
  EXPECT_EQ(c.materials[0].reflection.factor, 0.5f);
  EXPECT_EQ(c.materials[0].reflection.roughness, 0.0f);  // the block replaces the glTF's
  EXPECT_EQ(c.materials[1].reflection.factor, 0.5f);
  EXPECT_INPUT_ERROR(
      loadSceneGltf(parseSceneFile(
          head + R"(, "materials": {"mirror": {"reflection": {"factor": 2}}}})", "s.json")),
      "materials.mirror.reflection.factor", "out of range");
  EXPECT_INPUT_ERROR(
      loadSceneGltf(parseSceneFile(
          head + R"(, "materials": {"mirror": {"reflection": {"shine": 1}}}})", "s.json")),
      "materials.mirror.reflection.shine", "unknown field");
  doc["materials"][0]["extras"]["moire"]["reflection"]["roughness"] = "rough";
  test::writeText(gltf, doc.dump());
  EXPECT_INPUT_ERROR(loadSceneGltf(parseSceneFile(head + "}", "s.json")),
                     "materials[0].extras.moire.reflection.roughness", "expected a finite number");
}

}  // namespace
}  // namespace moire
