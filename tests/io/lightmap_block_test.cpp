// The `lightmap` material block (docs/SCENE_FORMAT.md "Light maps"): fields, defaults,
// where the image is found, and errors that name the field where the block was written.
#include <gtest/gtest.h>

#include "core/scene.hpp"
#include "expect_input_error.hpp"
#include "gltf_test_util.hpp"
#include "io/gltf_loader.hpp"
#include "io/image_io.hpp"
#include "io/scene_file.hpp"
#include "io_test_util.hpp"

namespace moire {
namespace {

using test::json;

// One triangle (TEXCOORD_0 only) with material "floor", whose glTF extras carry `block`.
std::string writeModel(test::TempDir& dir, const json& block) {
  json doc = test::triangleDoc(test::dataUri(test::triangleBin()));
  doc["meshes"][0]["primitives"][0]["material"] = 0;
  doc["materials"] = {{{"name", "floor"}}};
  if (!block.is_null()) doc["materials"][0]["extras"] = {{"moire", {{"lightmap", block}}}};
  const std::string path = dir.file("m.gltf");
  test::writeText(path, doc.dump());
  return path;
}

SceneFile sceneWith(const std::string& gltf, const std::string& materials,
                    const std::string& path = "s.json") {
  return parseSceneFile(R"({"gltf": ")" + gltf + R"(", "materials": )" + materials + "}", path);
}

TEST(IoLightmapBlock, ReadsTheImageBesideTheFileThatNamesIt) {
  test::TempDir dir;
  ImageF img(2, 2, glm::vec4(0.25f, 0.5f, 1.0f, 1.0f));
  writeImage(img, dir.file("lm.exr"));
  // From the glTF's extras: relative to the glTF's folder. No TEXCOORD_1 in the mesh: texcoord 0.
  const Scene s = loadGltf(writeModel(dir, {{"image", "lm.exr"}, {"intensity", 2}}));
  const LightmapSettings& lm = s.materials[0].lightmap;
  ASSERT_TRUE(lm.enabled);
  ASSERT_TRUE(lm.texels);
  EXPECT_EQ(lm.texels->at(1, 1), glm::vec4(0.25f, 0.5f, 1.0f, 1.0f));
  EXPECT_EQ(lm.texcoord, 0);
  EXPECT_EQ(lm.mode, LightmapMode::Multiply);
  EXPECT_EQ(lm.intensity, 2.0f);
  // From a scene file: relative to the scene file's folder; it replaces the glTF's block.
  const std::string gltf = writeModel(dir, json());
  const Scene t = loadSceneGltf(sceneWith(
      gltf, R"({"floor": {"lightmap": {"image": "lm.exr", "mode": "ambient", "texcoord": 1}}})",
      dir.file("s.json")));
  ASSERT_TRUE(t.materials[0].lightmap.texels);
  EXPECT_EQ(t.materials[0].lightmap.mode, LightmapMode::Ambient);
  EXPECT_EQ(t.materials[0].lightmap.texcoord, 1);
  // enabled false needs nothing else; absent block: no light map.
  EXPECT_FALSE(loadSceneGltf(sceneWith(gltf, R"({"*": {"lightmap": {"enabled": false}}})"))
                   .materials[0]
                   .lightmap.enabled);
  EXPECT_FALSE(loadGltf(gltf).materials[0].lightmap.enabled);
}

TEST(IoLightmapBlock, ErrorsNameTheField) {
  test::TempDir dir;
  const std::string gltf = writeModel(dir, json());
  auto load = [&](const std::string& block) {
    (void)loadSceneGltf(sceneWith(gltf, R"({"floor": {"lightmap": )" + block + "}}"));
  };
  EXPECT_INPUT_ERROR(load(R"({"image": "a.exr", "mode": "add"})"), "materials.floor.lightmap.mode",
                     "one of multiply, ambient, only");
  EXPECT_INPUT_ERROR(load(R"({"image": "a.exr", "texcoord": 2})"),
                     "materials.floor.lightmap.texcoord", "allowed: one of 0, 1");
  EXPECT_INPUT_ERROR(load(R"({"image": "a.exr", "intensity": -1})"),
                     "materials.floor.lightmap.intensity", ">= 0");
  EXPECT_INPUT_ERROR(load(R"({"image": "a.exr", "colour": 1})"), "materials.floor.lightmap.colour",
                     "unknown field");
  EXPECT_INPUT_ERROR(load(R"({"mode": "only"})"), "materials.floor.lightmap.image", "required");
  EXPECT_INPUT_ERROR(load(R"({"image": "a.exr", "enabled": 1})"),
                     "materials.floor.lightmap.enabled", "true or false");
  // A glTF's extras may not reach outside its folder (as images[i].uri may not).
  EXPECT_INPUT_ERROR(loadGltf(writeModel(dir, {{"image", "../x.exr"}})),
                     "materials[0].extras.moire.lightmap.image", "outside the glTF's folder");
  // A missing or unreadable image is kept as an error for the renderers (the bake writes it).
  test::writeText(dir.file("bad.exr"), "not an image");
  for (const char* name : {"missing.exr", "bad.exr"}) {
    const Scene s = loadGltf(writeModel(dir, {{"image", name}}));
    EXPECT_FALSE(s.materials[0].lightmap.texels);
    EXPECT_INPUT_ERROR((void)s.materials[0].lightmap.require(),
                       "materials[0].extras.moire.lightmap.image", "");
  }
}

}  // namespace
}  // namespace moire
